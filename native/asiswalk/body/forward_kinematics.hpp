#pragma once
// Forward kinematics of a Motion: world positions (and optionally world
// rotations) of every joint, End Sites included, for a range of frames.
// One pass per frame over the depth-first parent array (parents before
// children), so a frame costs J quaternion products: cheap enough to call per
// frame from the synthesis.
#include <cstdint>
#include <vector>

#include "asiswalk/body/motion.hpp"

namespace asiswalk::body {

struct FkOptions {
  std::int64_t first_frame = 0;   // >= 0
  std::int64_t frame_count = -1;  // -1 = to the last frame; else >= 0 and within the clip
  bool rotations = false;         // also return world rotations
};

struct FkResult {
  std::int64_t frames = 0;
  std::int64_t joints = 0;
  std::vector<float> positions;   // frames x joints x 3, metres, Z up
  std::vector<float> rotations;   // frames x joints x 4 (w, x, y, z) when asked, else empty
};

FkResult forward_kinematics(const Motion& motion, const FkOptions& options = {});

// One frame into caller memory (positions J x 3 doubles; rotations J x 4 or
// nullptr). No allocation: the per-frame entry point.
void forward_kinematics_frame(const Motion& motion, std::int64_t frame, double* positions,
                              double* rotations);

}  // namespace asiswalk::body
