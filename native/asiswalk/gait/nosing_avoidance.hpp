#pragma once
// A11 (method §4.3.5): raise the swing ankle height z'_A(phi) so that the swing toe
// clears the stair nosings it passes under.
//
// For each nosing point n (e.g. n_{m,n}, n_{m,n+1}) the phase phi_k where the toe
// passes under it is where the toe's plan coordinate along `forward` reaches the
// nosing's (first crossing from behind to ahead; linear between samples). The
// penetration depth d_k = dist_V(toe(phi_k), n) = n.z + clearance - toe.z(phi_k)
// (vertical distance; positive when the toe is below the nosing plus the margin).
// When some d_k > 0, z''_A is the clamped cubic spline through
//   (0, z'_A(0)), (phi_k, z'_A(phi_k) + max(d_k, 0)) ..., (1, z'_A(1)),
//   slope v0 at 0 (paper 0) and v1 at 1 (paper z'_A-dot(1)).
// A crossing that does not penetrate keeps its knot at z'_A(phi_k) (d clamped at 0,
// so that the spline never lowers the toe there). No penetration: z'' = z' (no-op).
// The toe moves rigidly with the ankle vertically, so after the correction the toe is
// at n.z + clearance exactly at every penetrating crossing.
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "asiswalk/gait/cubic_spline.hpp"
#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct NosingAvoidanceOptions {
  double clearance = 0.0;       // metres, margin added to each depth (>= 0); issue asks >= 0.01
  double start_velocity = 0.0;  // v0, metres per unit phase (paper 0)
  // v1, metres per unit phase; NaN (default): z'_A-dot(1) by a second-order one-sided
  // difference of the last three samples
  double end_velocity = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> forward{0.0, 1.0};  // locomotion direction in plan
  double merge_phase = 1e-6;    // crossings closer in phase than this share one knot
};

struct NosingCrossing {
  std::size_t nosing = 0;    // index into the nosing array
  double phase = 0.0;        // phi_k
  double toe_height = 0.0;   // toe z at phi_k before the correction, metres
  double depth = 0.0;        // d_k = nosing z + clearance - toe z (may be negative: no penetration)
};

struct NosingAvoidanceResult {
  std::vector<double> ankle_height;        // N, z''_A(phi), metres
  std::vector<NosingCrossing> crossings;   // sorted by phase
  bool corrected = false;                  // false: z'' == z' (no penetration)
  double end_velocity = 0.0;               // v1 used, metres per unit phase
  // Smallest toe height above a crossed nosing, before and after (metres; +inf if none).
  double min_clearance_before = std::numeric_limits<double>::infinity();
  double min_clearance_after = std::numeric_limits<double>::infinity();
};

// phases: N (0 .. 1); ankle_height: N (z'_A); toe: N x 3 swing toe positions of the
// virtual swing foot (f'_A with theta_E^sw); nosings: M x 3 nosing points (M may be 0).
NosingAvoidanceResult avoid_nosings(ConstDoubles phases, ConstDoubles ankle_height,
                                    ConstDoubles toe, ConstDoubles nosings,
                                    const NosingAvoidanceOptions& options = {});

}  // namespace asiswalk::gait
