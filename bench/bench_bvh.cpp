// Benchmark: BVH parse and FK of a 10,000-frame CMU-size clip built in memory by
// repeating ../shared/data/mocap/cmu_114_13_walk.bvh, and the per-frame cost of the
// DHM pose (the synthesis' inner loop). The peer (Blender's importer) is timed by
// bench/bench_bvh_blender.py on the same kind of file.
//   build-body/bench/bench_bvh
#include <chrono>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/dhm.hpp"
#include "asiswalk/body/forward_kinematics.hpp"

using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main() {
  // The source tree from this file's path (bench/ has no source-dir define).
  const std::string root = std::filesystem::path(__FILE__).parent_path().parent_path().string();
  const std::string src = root + "/../shared/data/mocap/cmu_114_13_walk.bvh";
  std::ifstream in(src);
  if (!in) {
    std::printf("skipped: %s not found\n", src.c_str());
    return 0;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  std::size_t m = text.find("MOTION");
  std::string head = text.substr(0, m);
  std::size_t first = text.find('\n', text.find("Frame Time")) + 1;
  std::string frames = text.substr(first);
  const int want = 10000, per = 311;
  std::string body;
  for (int n = 0; n < want; n += per) body += frames;
  // Keep exactly `want` lines.
  std::size_t pos = 0;
  for (int i = 0; i < want; ++i) pos = body.find('\n', pos) + 1;
  body.resize(pos);
  std::string clip = head + "MOTION\nFrames: " + std::to_string(want) + "\nFrame Time: 0.0083333\n" + body;

  double best_parse = 1e9, best_fk = 1e9;
  asiswalk::body::Motion motion;
  for (int r = 0; r < 5; ++r) {
    auto t = Clock::now();
    motion = asiswalk::body::parse_bvh(clip.data(), clip.size(), "cmu_10k.bvh");
    best_parse = std::min(best_parse, since(t));
    t = Clock::now();
    auto fk = asiswalk::body::forward_kinematics(motion);
    best_fk = std::min(best_fk, since(t));
  }
  std::printf("clip: %lld frames x %zu joints, %.1f MB\n", static_cast<long long>(motion.frames), motion.names.size(),
              clip.size() / 1e6);
  std::printf("parse_bvh: %.1f ms   forward_kinematics (all frames): %.1f ms (%.2f us/frame)\n", best_parse * 1e3,
              best_fk * 1e3, best_fk / motion.frames * 1e6);
  asiswalk::body::Dhm dhm = asiswalk::body::dhm_from_stature(1.7);
  double dofs[41] = {0}, jp[23 * 3], fp[12 * 3];
  dofs[2] = dhm.pelvis_height;
  const int N = 200000;
  auto t = Clock::now();
  double sink = 0;
  for (int i = 0; i < N; ++i) {
    dofs[9] = (i % 90);
    asiswalk::body::dhm_pose(dhm, dofs, jp, nullptr, fp);
    sink += fp[2];
  }
  double dt = since(t);
  std::printf("dhm_pose (23 joints + 12 sole points): %.3f us/frame (checksum %.3f)\n", dt / N * 1e6, sink);
  return 0;
}
