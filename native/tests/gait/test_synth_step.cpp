// One synthesised step on flat and sloped ground from real reference clips
// (../shared/data/mocap; skipped when absent).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/retarget.hpp"
#include "asiswalk/error.hpp"
#include "asiswalk/gait/gait_analysis.hpp"
#include "asiswalk/gait/synth_common.hpp"
#include "asiswalk/gait/synth_step.hpp"
#include <Eigen/Geometry>
#include "test_support.hpp"

using namespace asiswalk;
using namespace asiswalk::gait;

namespace {

struct Reference {
  body::RetargetResult rt;
  GaitAnalysisResult ga;
  bool ok = false;
};

Reference load(const std::string& clip) {
  Reference r;
  const auto dir = test::shared_data_dir();
  if (dir.empty()) return r;
  const auto path = dir / "mocap" / clip;
  if (!std::filesystem::exists(path)) return r;
  r.rt = body::retarget(body::read_bvh(path.string()));
  r.ga = analyse_gait(r.rt.body, r.rt.dofs.data(), r.rt.frames, r.rt.frame_time, path.string());
  r.ok = r.ga.reference_step >= 0;
  return r;
}

// mean |synth - ref| of one DOF over the step, degrees
double mean_abs(const std::vector<double>& a, const std::vector<double>& b, int dof) {
  const std::size_t n = a.size() / body::kDhmDofCount;
  double s = 0;
  for (std::size_t i = 0; i < n; ++i)
    s += std::abs(a[i * body::kDhmDofCount + dof] - b[i * body::kDhmDofCount + dof]);
  return s / n;
}

}  // namespace

TEST_CASE("flat step with the reference stride: synthesised hip and knee track the reference") {
  const char* clips[] = {"dataset-2_walk_normal_001.bvh", "cmu_114_13_walk.bvh", "dataset-2_walk_elderly_001.bvh"};
  int used = 0;
  for (const char* clip : clips) {
    auto ref = load(clip);
    if (!ref.ok) {
      MESSAGE("skipped " << std::string(clip) << " (absent or no gait step)");
      continue;
    }
    ++used;
    const auto& step = ref.ga.steps[ref.ga.reference_step];
    auto r = synthesise_step(ref.rt.body, step, ref.ga.phases);
    const int dofs[4] = {body::dof_index("hip_l_flexion"), body::dof_index("knee_l_flexion"),
                         body::dof_index("hip_r_flexion"), body::dof_index("knee_r_flexion")};
    double m[4];
    for (int k = 0; k < 4; ++k) m[k] = mean_abs(r.dofs, step.dofs, dofs[k]);
    MESSAGE(std::string(clip) << ": mean |synth - ref| hip_l " << m[0] << " knee_l " << m[1] << " hip_r " << m[2]
                 << " knee_r " << m[3] << " deg; max ankle error " << r.max_ankle_error
                 << " m; unreached " << r.unreached_frames << " clamped " << r.clamped_frames);
    // the fidelity targets: hip <= 3 deg, knee <= 4 deg mean absolute difference
    CHECK(m[0] <= 3.0);
    CHECK(m[2] <= 3.0);
    CHECK(m[1] <= 4.0);
    CHECK(m[3] <= 4.0);
    CHECK(r.max_ankle_error < 0.01);
    // as printed (phi' warp of the reference height), reported for comparison
    SynthStepOptions printed;
    printed.remap_reference_height = true;
    auto rp = synthesise_step(ref.rt.body, step, ref.ga.phases, printed);
    MESSAGE(std::string(clip) << " (Eqs. 2-3 as printed): hip_l " << mean_abs(rp.dofs, step.dofs, dofs[0])
                 << " knee_l " << mean_abs(rp.dofs, step.dofs, dofs[1]) << " hip_r "
                 << mean_abs(rp.dofs, step.dofs, dofs[2]) << " knee_r "
                 << mean_abs(rp.dofs, step.dofs, dofs[3]) << " deg");
  }
  if (used == 0) MESSAGE("no reference clip available: test skipped");
}

TEST_CASE("sloped step: the swing foot lands h_t higher, the pelvis rises by g_P(1), ROM kept") {
  auto ref = load("dataset-2_walk_normal_001.bvh");
  if (!ref.ok) {
    MESSAGE("reference clip absent: skipped");
    return;
  }
  const auto& step = ref.ga.steps[ref.ga.reference_step];
  const double ht = step.length * std::tan(6.0 * kPi / 180.0);  // a 6 deg ramp
  SynthStepOptions o;
  o.terrain_height = ht;
  auto r = synthesise_step(ref.rt.body, step, ref.ga.phases, o);
  auto flat = synthesise_step(ref.rt.body, step, ref.ga.phases);
  const std::size_t n = ref.ga.phases.size();
  CHECK(r.swing_ankle[3 * (n - 1) + 2] - flat.swing_ankle[3 * (n - 1) + 2] == doctest::Approx(ht).epsilon(1e-9));
  const double ratio = (step.pelvis[3 * (n - 1) + 1] - step.pelvis[1]) /
                       (step.swing_ankle[3 * (n - 1) + 1] - step.swing_ankle[1]);
  CHECK(r.pelvis[3 * (n - 1) + 2] - flat.pelvis[3 * (n - 1) + 2] == doctest::Approx(ratio * ht).epsilon(1e-9));
  const auto& table = body::dof_table();
  for (std::size_t i = 0; i < n; ++i)
    for (const char* name : {"hip_l_flexion", "hip_r_flexion", "knee_l_flexion", "knee_r_flexion",
                             "hip_l_adduction", "hip_r_adduction"}) {
      const int d = body::dof_index(name);
      CHECK(r.dofs[i * body::kDhmDofCount + d] >= table[d].min - 1e-9);
      CHECK(r.dofs[i * body::kDhmDofCount + d] <= table[d].max + 1e-9);
    }
  std::size_t swing_missed = 0, stance_missed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    stance_missed += !r.reached[2 * i];
    swing_missed += !r.reached[2 * i + 1];
  }
  MESSAGE("6 deg ramp, h_t " << ht << " m: stance leg short in " << stance_missed
                             << " frames, swing leg in " << swing_missed << ", heel rise in "
                             << r.heel_rise_frames << " frames, max ankle error "
                             << r.max_ankle_error << " m (pelvis rise g_P(1) " << ratio * ht << " m)");
  CHECK(swing_missed == 0);
  CHECK(stance_missed == 0);  // the heel rises about the toe where the leg would fall short
  CHECK(r.heel_rise_frames > 0);
  // the stance toe joint stays where the reference put it (no slide) while the heel rises
  const int toe_j = step.stance_foot == 0 ? body::kToeL : body::kToeR;
  double ja[body::kDhmJointCount * 3], jb[body::kDhmJointCount * 3];
  double slide = 0;
  for (std::size_t i = 0; i < n; ++i) {
    body::dhm_pose(ref.rt.body, &r.dofs[i * body::kDhmDofCount], ja, nullptr, nullptr);
    body::dhm_pose(ref.rt.body, &step.dofs[i * body::kDhmDofCount], jb, nullptr, nullptr);
    slide = std::max(slide, std::sqrt(std::pow(ja[3 * toe_j] - jb[3 * toe_j], 2) +
                                      std::pow(ja[3 * toe_j + 1] - jb[3 * toe_j + 1], 2) +
                                      std::pow(ja[3 * toe_j + 2] - jb[3 * toe_j + 2], 2)));
  }
  MESSAGE("stance toe joint displacement from the reference: max " << slide << " m");
  CHECK(slide < 0.01);  // the stance-foot slide bound
  // without the heel rise the planted stance foot over-stretches the leg late in stance
  SynthStepOptions planted = o;
  planted.heel_rise = false;
  auto rp = synthesise_step(ref.rt.body, step, ref.ga.phases, planted);
  MESSAGE("without heel rise: unreached " << rp.unreached_frames << " frames, max ankle error "
                                          << rp.max_ankle_error << " m");
  CHECK(rp.heel_rise_frames == 0);
  CHECK(rp.max_ankle_error <= ratio * ht + 1e-3);
}

TEST_CASE("synthesise_step rejects bad input") {
  GaitStep empty;
  body::Dhm dhm = body::dhm_from_stature(1.7);
  std::vector<double> ph = uniform_phases(11);
  CHECK_THROWS_AS(synthesise_step(dhm, empty, ph), ParameterError);
  SynthStepOptions o;
  o.terrain_height = NAN;
  CHECK_THROWS_AS(synthesise_step(dhm, empty, ph, o), ParameterError);
}

TEST_CASE("ankle_dorsiflexion_for_elevation matches the DHM's own foot (heel, toe tip)") {
  body::Dhm dhm = body::dhm_from_stature(1.7);
  std::vector<double> q(body::kDhmDofCount, 0.0);
  q[2] = 0.95;
  const int knee = body::dof_index("knee_r_flexion"), hip = body::dof_index("hip_r_flexion");
  const int dorsi = body::dof_index("ankle_r_dorsiflexion"), inv = body::dof_index("ankle_r_inversion");
  double joints[body::kDhmJointCount * 3], rots[body::kDhmJointCount * 4];
  std::vector<double> feet(dhm.foot_points.size() * 3);
  int heel = -1, toe = -1;
  for (std::size_t i = 0; i < dhm.foot_points.size(); ++i) {
    if (dhm.foot_points[i].name == "heel_r") heel = static_cast<int>(i);
    if (dhm.foot_points[i].name == "toe_r") toe = static_cast<int>(i);
  }
  REQUIRE(heel >= 0);
  REQUIRE(toe >= 0);
  for (double h : {-10.0, 20.0}) {
    for (double k : {5.0, 40.0}) {
      for (double d : {-20.0, 0.0, 12.0}) {
        q[hip] = h; q[knee] = k; q[dorsi] = d; q[inv] = 7.0;
        body::dhm_pose(dhm, q.data(), joints, rots, feet.data());
        const Eigen::Vector3d sole(feet[3 * heel] - feet[3 * toe], feet[3 * heel + 1] - feet[3 * toe + 1],
                                   feet[3 * heel + 2] - feet[3 * toe + 2]);
        const double elev = std::acos(sole.normalized().z());
        const double* kq = &rots[body::kKneeR * 4];
        const Eigen::Matrix3d shank = Eigen::Quaterniond(kq[0], kq[1], kq[2], kq[3]).toRotationMatrix();
        auto r = ankle_dorsiflexion_for_elevation(shank, elev, 0.0);
        CHECK(r.reached);
        CHECK(rad_to_deg(r.dorsiflexion) == doctest::Approx(d).epsilon(1e-7));
      }
    }
  }
}
