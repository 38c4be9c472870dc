// A12 analytic leg IK and contact plane, A8 CCD IK.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "asiswalk/error.hpp"
#include "asiswalk/gait/ccd_ik.hpp"
#include "asiswalk/gait/contact_plane.hpp"
#include "asiswalk/gait/leg_ik.hpp"

using namespace asiswalk;
using namespace asiswalk::gait;

namespace {
Eigen::Matrix3d pelvis_frame(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}
}  // namespace

TEST_CASE("leg FK: zero angles hang the leg straight down, flexion swings it forward") {
  LegGeometry g{0.4, 0.38, LegSide::Right};
  const Eigen::Vector3d hip(0.1, 0.0, 0.9);
  auto p = leg_forward_kinematics(hip, Eigen::Matrix3d::Identity(), {}, g);
  CHECK((p.ankle - Eigen::Vector3d(0.1, 0.0, 0.9 - 0.78)).norm() < 1e-15);
  LegAngles q;
  q.hip_flexion = kPi / 2;  // thigh horizontal forward, knee 90 deg: shank straight down
  q.knee_flexion = kPi / 2;
  p = leg_forward_kinematics(hip, Eigen::Matrix3d::Identity(), q, g);
  CHECK((p.knee - Eigen::Vector3d(0.1, 0.4, 0.9)).norm() < 1e-12);
  CHECK((p.ankle - Eigen::Vector3d(0.1, 0.4, 0.9 - 0.38)).norm() < 1e-12);
  LegAngles add;
  add.hip_adduction = 0.3;  // right leg: foot moves toward -x (midline)
  CHECK(leg_forward_kinematics(hip, Eigen::Matrix3d::Identity(), add, g).ankle.x() < 0.1);
  g.side = LegSide::Left;
  CHECK(leg_forward_kinematics(hip, Eigen::Matrix3d::Identity(), add, g).ankle.x() > 0.1);
}

TEST_CASE("leg IK round trip: FK(IK(FK(q))) == FK(q) within 1e-9 m, angles recovered") {
  const Eigen::Vector3d hip(0.3, -1.2, 0.95);
  int cases = 0;
  for (auto side : {LegSide::Right, LegSide::Left}) {
    LegGeometry g{0.43, 0.41, side};
    for (double yaw : {0.0, 0.7, -2.5}) {
      const Eigen::Matrix3d R = pelvis_frame(yaw, 0.1, -0.05);
      for (double f : {-0.3, 0.0, 0.4, 1.1}) {
        for (double a : {-0.2, 0.0, 0.15}) {
          for (double r : {-0.3, 0.0, 0.25}) {
            for (double k : {0.05, 0.6, 1.4}) {
              LegAngles q{f, a, r, k};
              const auto fk = leg_forward_kinematics(hip, R, q, g);
              const auto ik = solve_leg_ik(hip, R, fk.ankle, r, g);
              CHECK(ik.reached);
              CHECK(ik.clamped == 0u);
              CHECK(ik.distance_short < 1e-9);
              CHECK((ik.pose.ankle - fk.ankle).norm() < 1e-9);
              CHECK((ik.pose.knee - fk.knee).norm() < 1e-9);  // same branch: same knee
              CHECK(ik.angles.hip_flexion == doctest::Approx(f).epsilon(1e-9));
              CHECK(ik.angles.hip_adduction == doctest::Approx(a).epsilon(1e-9));
              CHECK(ik.angles.knee_flexion == doctest::Approx(k).epsilon(1e-9));
              ++cases;
            }
          }
        }
      }
    }
  }
  CHECK(cases == 648);
}

TEST_CASE("leg IK reports unreachable targets and ROM clamping") {
  LegGeometry g{0.4, 0.4, LegSide::Right};
  const Eigen::Vector3d hip(0, 0, 1);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  auto far = solve_leg_ik(hip, I, Eigen::Vector3d(0, 0.3, 0.0), 0.0, g);  // |d| = 1.044 > 0.8
  CHECK_FALSE(far.reached);
  CHECK(far.out_of_reach);
  CHECK(far.angles.knee_flexion == doctest::Approx(0.0));
  CHECK(far.distance_short == doctest::Approx(std::hypot(0.3, 1.0) - 0.8).epsilon(1e-9));
  CHECK(far.angles.hip_flexion == doctest::Approx(std::atan2(0.3, 1.0)).epsilon(1e-9));
  // knee would need 160 deg > 150 deg max
  const double k = deg_to_rad(160.0), dist = 0.8 * std::cos(k / 2);
  auto bent = solve_leg_ik(hip, I, hip - Eigen::Vector3d(0, 0, dist), 0.0, g);
  CHECK_FALSE(bent.reached);
  CHECK((bent.clamped & kKneeFlexionBit) != 0u);
  CHECK(rad_to_deg(bent.angles.knee_flexion) == doctest::Approx(150.0));
  CHECK(bent.distance_short > 0.01);
  // a hip internal rotation beyond the ROM is clamped first, the ankle still reached
  LegIkOptions o;
  o.hip_internal_rotation_max_deg = 10.0;
  LegAngles q{0.3, 0.05, deg_to_rad(20.0), 0.5};
  auto fk = leg_forward_kinematics(hip, I, q, g);
  auto rot = solve_leg_ik(hip, I, fk.ankle, q.hip_internal_rotation, g, o);
  CHECK((rot.clamped & kHipInternalRotationBit) != 0u);
  CHECK(rad_to_deg(rot.angles.hip_internal_rotation) == doctest::Approx(10.0));
  CHECK(rot.reached);
}

TEST_CASE("leg IK rejects bad input") {
  LegGeometry g{0.4, 0.4, LegSide::Right};
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d hip(0, 0, 1), t(0, 0.1, 0.3);
  CHECK_THROWS_AS(solve_leg_ik(hip, I, Eigen::Vector3d(NAN, 0, 0), 0.0, g), ParameterError);
  CHECK_THROWS_AS(solve_leg_ik(hip, 2.0 * I, t, 0.0, g), ParameterError);
  CHECK_THROWS_AS(solve_leg_ik(hip, I, t, NAN, g), ParameterError);
  CHECK_THROWS_AS(solve_leg_ik(hip, I, t, 0.0, LegGeometry{0.0, 0.4, LegSide::Left}), ParameterError);
  LegIkOptions o;
  o.knee_flexion_min_deg = 10;
  o.knee_flexion_max_deg = 5;
  CHECK_THROWS_AS(solve_leg_ik(hip, I, t, 0.0, g, o), ParameterError);
  // the hip itself as target: no crash, reported as not reached (folded leg needs L1 != L2)
  auto at_hip = solve_leg_ik(hip, I, hip, 0.0, g);
  CHECK(std::isfinite(at_hip.distance_short));
}

namespace {
// points on the plane z = 0.1 x - 0.05 y + 0.3 over a 0.5 m square, 1 cm apart
std::vector<float> sloped_points() {
  std::vector<float> p;
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j) {
      const double x = 0.01 * i, y = 0.01 * j;
      p.insert(p.end(), {float(x), float(y), float(0.1 * x - 0.05 * y + 0.3)});
    }
  return p;
}
}  // namespace

TEST_CASE("contact plane: least-squares plane of the local walk surface") {
  auto w = sloped_points();
  auto pl = fit_contact_plane(w, Eigen::Vector3d(0.05, 0.02, 0.3));
  REQUIRE(pl.found);
  const Eigen::Vector3d n = Eigen::Vector3d(-0.1, 0.05, 1.0).normalized();
  CHECK((pl.normal - n).norm() < 1e-6);
  CHECK(pl.rms_residual < 1e-7);
  CHECK(pl.slope_deg == doctest::Approx(rad_to_deg(std::acos(n.z()))).epsilon(1e-5));
  CHECK(pl.point_count > 250);
  // toe 2 mm below the plane -> p_c becomes the toe; 2 mm above -> unchanged
  const Eigen::Vector3d heel(0.0, 0.0, 0.3), on(0.1, 0.05, 0.1 * 0.1 - 0.05 * 0.05 + 0.3);
  auto below = update_contact_point(heel, on - 0.002 * n, pl);
  CHECK(below.switched_to_toe);
  CHECK(below.toe_height == doctest::Approx(-0.002).epsilon(1e-4));
  CHECK((below.contact - (on - 0.002 * n)).norm() < 1e-15);
  auto above = update_contact_point(heel, on + 0.002 * n, pl);
  CHECK_FALSE(above.switched_to_toe);
  CHECK(above.contact == heel);
}

TEST_CASE("contact plane: too few or collinear points are not a plane") {
  std::vector<float> line;
  for (int i = 0; i < 10; ++i) line.insert(line.end(), {0.01f * i, 0.0f, 0.0f});
  auto pl = fit_contact_plane(line, Eigen::Vector3d(0.05, 0, 0));
  CHECK_FALSE(pl.found);
  CHECK(pl.point_count == 10);
  auto none = fit_contact_plane(std::vector<float>{}, Eigen::Vector3d(0, 0, 0));
  CHECK_FALSE(none.found);
  auto keep = update_contact_point(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, -5), none);
  CHECK_FALSE(keep.switched_to_toe);
  ContactPlaneOptions o;
  o.radius = -1;
  CHECK_THROWS_AS(fit_contact_plane(line, Eigen::Vector3d(0, 0, 0), o), ParameterError);
  CHECK_THROWS_AS(fit_contact_plane(line, Eigen::Vector3d(NAN, 0, 0)), ParameterError);
}

namespace {
// A planar 3-link arm in the y-z plane turning about x, then a spatial 7-joint leg-like chain.
CcdChain planar_arm(double limit = kPi) {
  CcdChain c;
  for (int i = 0; i < 3; ++i) {
    CcdJoint j;
    j.offset = i == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0.3, 0);
    j.axis = Eigen::Vector3d::UnitX();
    j.min_angle = -limit;
    j.max_angle = limit;
    c.joints.push_back(j);
  }
  c.end_offset = Eigen::Vector3d(0, 0.3, 0);
  return c;
}
}  // namespace

TEST_CASE("CCD IK reaches reachable targets within 1 mm") {
  auto c = planar_arm();
  std::vector<double> q0{0.1, 0.2, 0.3};
  for (auto t : {Eigen::Vector3d(0, 0.5, 0.3), Eigen::Vector3d(0, -0.2, 0.6), Eigen::Vector3d(0, 0.1, -0.4)}) {
    auto r = solve_ccd_ik(c, q0, t);
    CHECK(r.converged);
    CHECK(r.error <= 0.001);
    CHECK((ccd_forward_kinematics(c, r.angles) - t).norm() == doctest::Approx(r.error).epsilon(1e-9));
  }
  // spatial chain: 3-DOF hip, knee, 3-DOF ankle-like wrist
  CcdChain leg;
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  for (int i = 0; i < 3; ++i) leg.joints.push_back({Eigen::Vector3d::Zero(), axes[i], -1.5, 1.5});
  leg.joints.push_back({Eigen::Vector3d(0, 0, -0.42), Eigen::Vector3d::UnitX(), -2.5, 0.0});
  for (int i = 0; i < 3; ++i)
    leg.joints.push_back({i == 0 ? Eigen::Vector3d(0, 0, -0.41) : Eigen::Vector3d::Zero(), axes[i], -0.6, 0.6});
  leg.end_offset = Eigen::Vector3d(0, 0.15, -0.06);
  std::vector<double> q(7, 0.0);
  const Eigen::Vector3d t(0.05, 0.35, -0.7);
  auto r = solve_ccd_ik(leg, q, t);
  CHECK(r.converged);
  CHECK(r.error <= 0.001);
  for (std::size_t i = 0; i < 7; ++i) {
    CHECK(r.angles[i] >= leg.joints[i].min_angle);
    CHECK(r.angles[i] <= leg.joints[i].max_angle);
  }
}

TEST_CASE("CCD IK never leaves the ROM and reports non-convergence") {
  auto c = planar_arm(deg_to_rad(20.0));  // tight limits: cannot curl back
  std::vector<double> q0{0.0, 0.0, 0.0};
  auto r = solve_ccd_ik(c, q0, Eigen::Vector3d(0, -0.5, 0.0));
  CHECK_FALSE(r.converged);
  CHECK(r.error > 0.001);
  for (std::size_t i = 0; i < 3; ++i) CHECK(std::abs(r.angles[i]) <= deg_to_rad(20.0) + 1e-15);
  auto far = solve_ccd_ik(planar_arm(), q0, Eigen::Vector3d(0, 2.0, 0.0));  // beyond 0.9 m reach
  CHECK_FALSE(far.converged);
  CHECK(far.error == doctest::Approx(1.1).epsilon(1e-3));
  std::vector<double> outside{0.0, 2.0, 0.0};
  auto cl = solve_ccd_ik(c, outside, Eigen::Vector3d(0, 0.8, 0.1));
  CHECK(cl.initial_clamped);
  CHECK(cl.angles[1] <= deg_to_rad(20.0));
}

TEST_CASE("CCD IK rejects bad input") {
  auto c = planar_arm();
  std::vector<double> q0{0, 0, 0}, q2{0, 0};
  CHECK_THROWS_AS(solve_ccd_ik(c, q2, Eigen::Vector3d(0, 0.5, 0)), ParameterError);
  CHECK_THROWS_AS(solve_ccd_ik(c, q0, Eigen::Vector3d(0, NAN, 0)), ParameterError);
  auto bad = c;
  bad.joints[1].axis = Eigen::Vector3d::Zero();
  CHECK_THROWS_AS(solve_ccd_ik(bad, q0, Eigen::Vector3d(0, 0.5, 0)), ParameterError);
  CHECK_THROWS_AS(solve_ccd_ik(CcdChain{}, {}, Eigen::Vector3d(0, 0.5, 0)), ParameterError);
  CcdIkOptions o;
  o.tolerance = 0.0;
  CHECK_THROWS_AS(solve_ccd_ik(c, q0, Eigen::Vector3d(0, 0.5, 0), o), ParameterError);
}

TEST_CASE("A10 -> A12: ankle dorsiflexion for an elevation angle, round trip and the DHM's feet") {
  for (double f : {-0.4, 0.0, 0.3, 0.9}) {
    for (double k : {0.0, 0.5, 1.2}) {
      const Eigen::Matrix3d shank = pelvis_frame(0.4, 0.05, 0.1) *
                                    Eigen::AngleAxisd(f - k, Eigen::Vector3d::UnitX()).toRotationMatrix();
      for (double d : {-0.6, -0.1, 0.0, 0.25}) {
        const Eigen::Vector3d y = std::cos(d) * shank.col(1) + std::sin(d) * shank.col(2);
        const double elev = std::acos(-y.z());
        auto r = ankle_dorsiflexion_for_elevation(shank, elev, d + 0.05);
        CHECK(r.reached);
        CHECK(r.dorsiflexion == doctest::Approx(d).epsilon(1e-9));
        CHECK(r.elevation == doctest::Approx(elev).epsilon(1e-9));
      }
    }
  }
  // vertical shank: dorsiflexion d tilts the sole by d, theta_E = pi/2 + d
  auto flat = ankle_dorsiflexion_for_elevation(Eigen::Matrix3d::Identity(), kPi / 2 + 0.2, 0.0);
  CHECK(flat.dorsiflexion == doctest::Approx(0.2).epsilon(1e-12));
  CHECK_THROWS_AS(ankle_dorsiflexion_for_elevation(Eigen::Matrix3d::Identity(), NAN), ParameterError);
}
