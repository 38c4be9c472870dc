// A10 elevation angles, A8 stance-angle interpolation and A11 nosing avoidance.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "asiswalk/error.hpp"
#include "asiswalk/gait/elevation_angles.hpp"
#include "asiswalk/gait/nosing_avoidance.hpp"
#include "asiswalk/gait/stance_interpolation.hpp"

using namespace asiswalk;
using namespace asiswalk::gait;

namespace {
// Flat-walk elevation angles: stance near pi/2 mid-stance, swing dips to a minimum at 0.3.
struct FlatAngles {
  std::vector<double> ph, st, sw;
  explicit FlatAngles(std::size_t n = 101) {
    ph = uniform_phases(n);
    for (double p : ph) {
      st.push_back(kPi / 2 + 0.3 * (p - 0.5));                 // linear: slope 0.3
      sw.push_back(kPi / 2 + 0.6 * (p - 0.3) * (p - 0.3) - 0.4);  // minimum at phi = 0.3
    }
  }
};
}  // namespace

TEST_CASE("A10: splines pass the section's knots with the line-fit end velocities") {
  FlatAngles f;
  const double st_now = kPi / 2 - 0.2, sw_now = kPi / 2 - 0.1;
  auto r = interpolate_elevation_angles(f.ph, f.st, f.sw, st_now, sw_now);
  CHECK(r.phi_min == doctest::Approx(0.3).epsilon(1e-12));
  CHECK(r.stance[0] == doctest::Approx(st_now).epsilon(1e-14));
  CHECK(r.swing[0] == doctest::Approx(sw_now).epsilon(1e-14));
  for (int i = 1; i <= 4; ++i) CHECK(r.stance[20 * i] == doctest::Approx(f.st[20 * i]).epsilon(1e-12));
  CHECK(r.stance.back() == doctest::Approx(f.st.back()).epsilon(1e-14));
  CHECK(r.swing[30] == doctest::Approx(f.sw[30]).epsilon(1e-12));
  CHECK(r.swing[60] == doctest::Approx(f.sw[60]).epsilon(1e-12));
  CHECK(r.swing.back() == doctest::Approx(f.sw.back()).epsilon(1e-14));
  // velocities: stance linear -> 0.3 both ends; swing 1.2 (p - 0.3): line fit of a parabola
  // over [0.9, 1] has the slope at the window centre, 1.2 * 0.65 = 0.78; over [0, 0.1]: -0.3
  CHECK(r.stance_start_velocity == doctest::Approx(0.3).epsilon(1e-10));
  CHECK(r.stance_end_velocity == doctest::Approx(0.3).epsilon(1e-10));
  CHECK(r.swing_end_velocity == doctest::Approx(0.78).epsilon(1e-10));
  CHECK(r.swing_start_velocity == doctest::Approx(-0.3).epsilon(1e-10));
  CHECK(r.stance_spline.derivative(0.0) == doctest::Approx(0.3).epsilon(1e-10));
  CHECK(r.swing_spline.derivative(1.0) == doctest::Approx(0.78).epsilon(1e-10));
}

TEST_CASE("A10: on stairs the swing foot lands with the sole horizontal (pi/2)") {
  FlatAngles f;
  ElevationAngleOptions o;
  o.on_stairs = true;
  auto r = interpolate_elevation_angles(f.ph, f.st, f.sw, f.st[0], f.sw[0], o);
  CHECK(r.swing.back() == doctest::Approx(kPi / 2).epsilon(1e-14));
  CHECK(r.stance.back() == doctest::Approx(f.st.back()).epsilon(1e-14));
}

TEST_CASE("A10 rejects bad input") {
  FlatAngles f;
  auto sw = f.sw;
  sw[5] = NAN;
  CHECK_THROWS_AS(interpolate_elevation_angles(f.ph, f.st, sw, 1.0, 1.0), ParameterError);
  CHECK_THROWS_AS(interpolate_elevation_angles(f.ph, f.st, f.sw, NAN, 1.0), ParameterError);
  std::vector<double> short_st(f.st.begin(), f.st.end() - 1);
  CHECK_THROWS_AS(interpolate_elevation_angles(f.ph, short_st, f.sw, 1.0, 1.0), ParameterError);
  ElevationAngleOptions o;
  o.min_search_end = 0.7;  // beyond the 0.6 knot
  CHECK_THROWS_AS(interpolate_elevation_angles(f.ph, f.st, f.sw, 1.0, 1.0, o), ParameterError);
  FlatAngles coarse(5);  // phases 0, .25, .5, .75, 1: one sample in [0.9, 1]
  CHECK_THROWS_AS(interpolate_elevation_angles(coarse.ph, coarse.st, coarse.sw, 1.0, 1.0),
                  ParameterError);
}

TEST_CASE("A8: stance angles pass the current angle, the reference at 0.4/0.5/0.6 and F_t") {
  auto ph = uniform_phases(101);
  const std::size_t J = 2;
  std::vector<double> ref;
  for (double p : ph) {
    ref.push_back(0.3 - 0.5 * p);                       // hip: linear
    ref.push_back(0.1 + 0.2 * std::sin(kPi * p));       // knee
  }
  std::vector<double> start{0.31, 0.12}, end{-0.25, 0.09};
  auto r = interpolate_stance_angles(ph, ref, J, start, end);
  CHECK(r.angles[0] == doctest::Approx(0.31).epsilon(1e-14));
  CHECK(r.angles[1] == doctest::Approx(0.12).epsilon(1e-14));
  CHECK(r.angles[100 * J] == doctest::Approx(-0.25).epsilon(1e-14));
  CHECK(r.angles[100 * J + 1] == doctest::Approx(0.09).epsilon(1e-14));
  for (int i : {40, 50, 60})
    for (std::size_t c = 0; c < J; ++c)
      CHECK(r.angles[i * J + c] == doctest::Approx(ref[i * J + c]).epsilon(1e-12));
  CHECK(r.start_velocity[0] == doctest::Approx(-0.5).epsilon(1e-10));
  CHECK(r.end_velocity[0] == doctest::Approx(-0.5).epsilon(1e-10));
  // no start/end given and a linear reference: reproduced exactly
  auto same = interpolate_stance_angles(ph, ref, J);
  for (std::size_t i = 0; i < ph.size(); ++i)
    CHECK(same.angles[i * J] == doctest::Approx(ref[i * J]).epsilon(1e-12));
  StanceInterpolationOptions nat;
  nat.clamped_ends = false;
  auto rn = interpolate_stance_angles(ph, ref, J, start, end, nat);
  CHECK(rn.start_velocity[1] == 0.0);
  CHECK(rn.angles[50 * J + 1] == doctest::Approx(ref[50 * J + 1]).epsilon(1e-12));
}

TEST_CASE("A8 stance interpolation rejects bad input") {
  auto ph = uniform_phases(21);
  std::vector<double> ref(21 * 2, 0.1), two{0.0, 0.0}, three{0, 0, 0};
  CHECK_THROWS_AS(interpolate_stance_angles(ph, ref, 3), ParameterError);
  CHECK_THROWS_AS(interpolate_stance_angles(ph, ref, 2, three), ParameterError);
  CHECK_THROWS_AS(interpolate_stance_angles(ph, ref, 0), ParameterError);
  StanceInterpolationOptions o;
  o.reference_phases = {0.5, 0.4, 0.6};
  CHECK_THROWS_AS(interpolate_stance_angles(ph, ref, 2, {}, {}, o), ParameterError);
  ref[7] = INFINITY;
  CHECK_THROWS_AS(interpolate_stance_angles(ph, ref, 2), ParameterError);
}

namespace {
// A swing toe going up two stairs (risers 0.17 m, treads 0.28 m, nosings at y = 0.14, 0.42),
// the ankle 0.06 m above and 0.15 m behind the toe; its height is too low near the nosings.
struct StairSwing {
  std::vector<double> ph, z, toe, nosings{0.0, 0.14, 0.17, 0.0, 0.42, 0.34};
  StairSwing() {
    ph = uniform_phases(101);
    for (double p : ph) {
      const double y = -0.2 + 0.75 * p;                          // toe plan position
      const double zz = 0.08 + 0.34 * p * p * (3 - 2 * p);         // ankle height z'_A
      z.push_back(zz);
      toe.insert(toe.end(), {0.0, y, zz - 0.06});
    }
  }
};
}  // namespace

TEST_CASE("A11: knots at the crossings are lifted by the penetration depths") {
  StairSwing s;
  NosingAvoidanceOptions o;
  o.clearance = 0.01;
  auto r = avoid_nosings(s.ph, s.z, s.toe, s.nosings, o);
  REQUIRE(r.crossings.size() == 2);
  // toe y = -0.2 + 0.75 phi reaches 0.14 at phi = 0.34/0.75 and 0.42 at 0.62/0.75
  CHECK(r.crossings[0].phase == doctest::Approx(0.34 / 0.75).epsilon(1e-12));
  CHECK(r.crossings[1].phase == doctest::Approx(0.62 / 0.75).epsilon(1e-12));
  CHECK(r.corrected);
  for (const auto& c : r.crossings) {
    const double nz = s.nosings[3 * c.nosing + 2];
    CHECK(c.depth == doctest::Approx(nz + 0.01 - c.toe_height).epsilon(1e-12));
  }
  CHECK(r.min_clearance_before < 0.0);
  CHECK(r.min_clearance_after == doctest::Approx(0.01).epsilon(1e-9));
  CHECK(r.ankle_height.front() == doctest::Approx(s.z.front()).epsilon(1e-14));
  CHECK(r.ankle_height.back() == doctest::Approx(s.z.back()).epsilon(1e-14));
  // v1 = z'_A-dot(1): smoothstep has zero slope at 1; the one-sided difference is O(h^2)
  CHECK(std::abs(r.end_velocity) < 1e-3);
}

TEST_CASE("A11: the corrected height honours v0 = 0 and v1 exactly") {
  StairSwing s;
  NosingAvoidanceOptions o;
  o.clearance = 0.02;
  o.end_velocity = 0.25;
  auto r = avoid_nosings(s.ph, s.z, s.toe, s.nosings, o);
  REQUIRE(r.corrected);
  // finite differences of the output near the ends (spline evaluated on the grid)
  const double h = 0.01;
  const double d0 = (-3 * r.ankle_height[0] + 4 * r.ankle_height[1] - r.ankle_height[2]) / (2 * h);
  const double d1 = (3 * r.ankle_height[100] - 4 * r.ankle_height[99] + r.ankle_height[98]) / (2 * h);
  CHECK(std::abs(d0) < 2e-3);
  CHECK(d1 == doctest::Approx(0.25).epsilon(2e-2));
  CHECK(r.end_velocity == 0.25);
}

TEST_CASE("A11: no penetration means no change") {
  StairSwing s;
  for (std::size_t i = 0; i < s.z.size(); ++i) {  // lift everything 0.3 m
    s.z[i] += 0.3;
    s.toe[3 * i + 2] += 0.3;
  }
  auto r = avoid_nosings(s.ph, s.z, s.toe, s.nosings);
  CHECK_FALSE(r.corrected);
  CHECK(r.crossings.size() == 2);
  CHECK(r.ankle_height == s.z);
  CHECK(r.min_clearance_after == r.min_clearance_before);
  auto none = avoid_nosings(s.ph, s.z, s.toe, std::vector<double>{});
  CHECK_FALSE(none.corrected);
  CHECK(std::isinf(none.min_clearance_before));
}

TEST_CASE("A11 rejects bad input") {
  StairSwing s;
  auto t = s.toe;
  t[10] = NAN;
  CHECK_THROWS_AS(avoid_nosings(s.ph, s.z, t, s.nosings), ParameterError);
  std::vector<double> four(4, 0.0);
  CHECK_THROWS_AS(avoid_nosings(s.ph, s.z, s.toe, four), ParameterError);
  NosingAvoidanceOptions o;
  o.clearance = -0.01;
  CHECK_THROWS_AS(avoid_nosings(s.ph, s.z, s.toe, s.nosings, o), ParameterError);
  std::vector<double> zshort(s.z.begin(), s.z.end() - 1);
  CHECK_THROWS_AS(avoid_nosings(s.ph, zshort, s.toe, s.nosings), ParameterError);
}
