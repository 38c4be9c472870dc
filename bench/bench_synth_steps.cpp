// Gait-synthesis building blocks (method §4.3, A7-A12) on one synthetic step of
// 101 phases (100 frames, the paper's step resolution): time per call of each
// block and their sum per synthesised step, against the target of <= 1 ms
// per step (the paper: 0.41 s per step).
//
//   bench_synth_steps [--repeat R] [--walk-points N] [--clip BVH]
//
// With a reference clip (default ../shared/data/mocap/dataset-2_walk_normal_001.bvh
// beside the clone; skipped when absent) it also times synthesise_step (A9 + leg IK
// for both legs over the step, the DHM pose per frame) on flat ground and a 6 deg ramp.
//
// Each block runs R times (default 2000); the median and best microseconds are
// printed. A7's flat footprint search scans N walk-surface points (default 200 000,
// a 2 cm grid over 80 m^2, about one corridor floor), as the paper's search does.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <filesystem>

#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/retarget.hpp"
#include "asiswalk/gait/ccd_ik.hpp"
#include "asiswalk/gait/contact_plane.hpp"
#include "asiswalk/gait/elevation_angles.hpp"
#include "asiswalk/gait/footprint.hpp"
#include "asiswalk/gait/leg_ik.hpp"
#include "asiswalk/gait/nosing_avoidance.hpp"
#include "asiswalk/gait/stance_interpolation.hpp"
#include "asiswalk/gait/synth_step.hpp"
#include "asiswalk/gait/terrain_adaptation.hpp"

using namespace asiswalk::gait;
using Clock = std::chrono::steady_clock;

namespace {

volatile double g_sink = 0;

struct Timing { double median_us, best_us; };

Timing time_it(int repeat, const std::function<double()>& f) {
  std::vector<double> t(repeat);
  for (int i = 0; i < repeat; ++i) {
    const auto a = Clock::now();
    g_sink = g_sink + f();
    t[i] = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front()};
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 2000;
  std::size_t walk_points = 200000;
  std::string clip = (std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() /
                      "shared" / "data" / "mocap" / "dataset-2_walk_normal_001.bvh").string();
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--clip") && i + 1 < argc) { clip = argv[++i]; continue; }
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--walk-points") && i + 1 < argc) walk_points = std::strtoul(argv[++i], nullptr, 10);
    else { std::fprintf(stderr, "usage: bench_synth_steps [--repeat R] [--walk-points N] [--clip BVH]\n"); return 2; }
  }
  const auto ph = uniform_phases(101);
  const std::size_t n = ph.size();
  std::vector<double> pelvis, ankle, st, sw, z, toe, ref;
  for (double p : ph) {
    pelvis.insert(pelvis.end(), {0.02 * std::sin(kPi * p), 0.7 * p, 0.9 + 0.02 * std::cos(2 * kPi * p)});
    ankle.insert(ankle.end(), {0.1, -0.7 + 1.4 * p * p * (3 - 2 * p), 0.08 + 0.1 * std::sin(kPi * p)});
    st.push_back(kPi / 2 + 0.3 * (p - 0.5));
    sw.push_back(kPi / 2 + 0.6 * (p - 0.3) * (p - 0.3) - 0.4);
    const double zz = 0.08 + 0.34 * p * p * (3 - 2 * p);
    z.push_back(zz);
    toe.insert(toe.end(), {0.0, -0.2 + 0.75 * p, zz - 0.06});
    for (int j = 0; j < 6; ++j) ref.push_back(0.2 * std::sin(kPi * p + j));
  }
  const std::vector<double> nosings{0.0, 0.14, 0.17, 0.0, 0.42, 0.34};

  // Walk surface: a grid of walk_points points at 2 cm (a square of side sqrt(N) * 2 cm).
  std::vector<float> w;
  const std::size_t side = static_cast<std::size_t>(std::sqrt(double(walk_points)));
  w.reserve(3 * side * side);
  for (std::size_t i = 0; i < side; ++i)
    for (std::size_t j = 0; j < side; ++j) w.insert(w.end(), {0.02f * i, 0.02f * j, 0.0f});
  const Eigen::Vector3d heel(0.02 * side / 2, 0.02 * side / 2, 0.0);

  CcdChain chain;
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  for (int i = 0; i < 3; ++i) chain.joints.push_back({Eigen::Vector3d::Zero(), axes[i], -1.5, 1.5});
  chain.joints.push_back({Eigen::Vector3d(0, 0, -0.42), Eigen::Vector3d::UnitX(), -2.5, 0.0});
  for (int i = 0; i < 3; ++i)
    chain.joints.push_back({i == 0 ? Eigen::Vector3d(0, 0, -0.41) : Eigen::Vector3d::Zero(), axes[i], -0.6, 0.6});
  chain.end_offset = Eigen::Vector3d(0, 0.15, -0.06);
  const std::vector<double> q0(7, 0.0);

  const LegGeometry leg{0.43, 0.41, LegSide::Right};
  std::vector<Eigen::Vector3d> targets(n);
  for (std::size_t i = 0; i < n; ++i) {
    const LegAngles q{0.5 * std::sin(2 * kPi * ph[i]), 0.05, 0.1, 0.2 + 0.9 * ph[i] * (1 - ph[i])};
    targets[i] = leg_forward_kinematics(Eigen::Vector3d(0, 0, 0.9), Eigen::Matrix3d::Identity(), q, leg).ankle;
  }

  struct Row { const char* name; const char* step; Timing t; bool per_step; };
  std::vector<Row> rows;
  rows.push_back({"adapt_to_terrain (101 phases)", "A9", time_it(repeat, [&] {
    return adapt_to_terrain(ph, pelvis, ankle, 0.17).pelvis[5]; }), true});
  rows.push_back({"interpolate_elevation_angles", "A10", time_it(repeat, [&] {
    return interpolate_elevation_angles(ph, st, sw, 1.4, 1.5).swing[7]; }), true});
  rows.push_back({"avoid_nosings (2 nosings)", "A11", time_it(repeat, [&] {
    return avoid_nosings(ph, z, toe, nosings).ankle_height[9]; }), true});
  rows.push_back({"solve_leg_ik x 101 frames x 2 legs", "A12", time_it(repeat, [&] {
    double s = 0;
    for (int leg_i = 0; leg_i < 2; ++leg_i)
      for (std::size_t i = 0; i < n; ++i)
        s += solve_leg_ik(Eigen::Vector3d(0, 0, 0.9), Eigen::Matrix3d::Identity(), targets[i], 0.1, leg).angles.knee_flexion;
    return s; }), true});
  rows.push_back({"interpolate_stance_angles (6 joints)", "A8", time_it(repeat, [&] {
    return interpolate_stance_angles(ph, ref, 6).angles[11]; }), true});
  rows.push_back({"solve_ccd_ik (7 joints, 1 mm)", "A8", time_it(repeat, [&] {
    return solve_ccd_ik(chain, q0, Eigen::Vector3d(0.05, 0.35, -0.7)).error; }), true});
  // P around the stance foot is fitted once per step; the toe test runs every frame.
  rows.push_back({"fit_contact_plane (scan of W)", "A12", time_it(std::max(1, repeat / 20), [&] {
    return fit_contact_plane(w, heel).normal.z(); }), false});
  const auto plane = fit_contact_plane(w, heel);
  rows.push_back({"update_contact_point x 101 frames", "A12", time_it(repeat, [&] {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i)
      s += update_contact_point(heel, heel + Eigen::Vector3d(0, 0.2, 0.01 - 0.0002 * i), plane).toe_height;
    return s; }), true});
  rows.push_back({"find_flat_footprint (scan of W)", "A7", time_it(std::max(1, repeat / 20), [&] {
    return find_flat_footprint(w, heel, Eigen::Vector3d(0, 1, 0), 0.7).footprint.y(); }), false});

  std::printf("gait synthesis blocks, one step of %zu phases, %d repeats, %zu walk-surface points\n",
              n, repeat, w.size() / 3);
  std::printf("%-40s %-4s %12s %12s\n", "block", "step", "median us", "best us");
  double sum = 0;
  for (const auto& r : rows) {
    std::printf("%-40s %-4s %12.2f %12.2f\n", r.name, r.step, r.t.median_us, r.t.best_us);
    if (r.per_step) sum += r.t.median_us;
  }
  std::printf("sum of A8-A12 blocks per step (median): %.2f us (target <= 1000 us)\n", sum);
  std::printf("(the two scans of W, once per step each, are listed apart: they grow with |W|;\n"
              " with them the step costs %.2f us at this |W|)\n",
              sum + rows[6].t.median_us + rows[8].t.median_us);
  if (std::filesystem::exists(clip)) {
    auto rt = asiswalk::body::retarget(asiswalk::body::read_bvh(clip));
    auto ga = analyse_gait(rt.body, rt.dofs.data(), rt.frames, rt.frame_time, clip);
    if (ga.reference_step >= 0) {
      const auto& step = ga.steps[ga.reference_step];
      SynthStepOptions ramp;
      ramp.terrain_height = step.length * std::tan(6.0 * kPi / 180.0);
      auto tf = time_it(repeat, [&] { return synthesise_step(rt.body, step, ga.phases).dofs[40]; });
      auto tr = time_it(repeat, [&] { return synthesise_step(rt.body, step, ga.phases, ramp).dofs[40]; });
      std::printf("synthesise_step (%zu frames), flat:  median %.2f us, best %.2f us\n", ga.phases.size(), tf.median_us, tf.best_us);
      std::printf("synthesise_step (%zu frames), 6 deg: median %.2f us, best %.2f us\n", ga.phases.size(), tr.median_us, tr.best_us);
      std::printf("100-step route at the flat figure: %.2f ms (target <= 100 ms)\n", tf.median_us * 100 / 1000.0);
    }
  } else {
    std::printf("(no reference clip at %s: synthesise_step not timed)\n", clip.c_str());
  }
  return 0;
}
