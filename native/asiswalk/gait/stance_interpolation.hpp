#pragma once
// A8 (method §4.3.2): stance-leg joint angles of the virtual flat step,
// theta_i^DHM(phi), by cubic spline through the reference angles theta_i^DB at the
// mid-stance phases phi_j in {0.4, 0.5, 0.6}.
//
// The paper names only the mid-stance knots (details in its ref. [6]). Our reading of
// the end conditions, one spline per joint:
//   phi = 0: the DHM's current stance-leg angle (continuity with the previous step;
//            the reference's angle at 0 when none is given),
//   phi = 1: the angle of the target posture F_t (CCD IK for stride w'; the reference's
//            angle at 1 when none is given),
//   slopes at 0 and 1: the reference's angular velocities by the same local line fit
//            as A10 (windows [0, w] and [1-w, 1]), or natural ends on request.
// With start = reference(0), end = reference(1), a reference that is linear in phase
// is reproduced exactly (the spline through collinear knots with the line's slopes).
#include <array>
#include <cstddef>
#include <vector>

#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct StanceInterpolationOptions {
  std::array<double, 3> reference_phases{0.4, 0.5, 0.6};  // phi_j, strictly inside (0, 1)
  bool clamped_ends = true;      // false: natural ends (S'' = 0) instead of the reference slopes
  double velocity_window = 0.1;  // phase width of the slope line fits, (0, 0.5]
};

struct StanceInterpolationResult {
  std::vector<double> angles;          // N x J (row per phase), radians
  std::vector<double> start_velocity;  // J, radians per unit phase (0 for natural ends)
  std::vector<double> end_velocity;    // J
};

// phases: N (0 .. 1); reference: N x J reference stance-leg angles theta^DB (radians,
// row per phase); start_angles, end_angles: J each, or empty to use the reference's.
StanceInterpolationResult interpolate_stance_angles(ConstDoubles phases, ConstDoubles reference,
                                                    std::size_t joint_count,
                                                    ConstDoubles start_angles = {},
                                                    ConstDoubles end_angles = {},
                                                    const StanceInterpolationOptions& options = {});

}  // namespace asiswalk::gait
