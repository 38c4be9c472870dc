#pragma once
// The walking trajectory S^O of method §4.2: initialised as node centres
// s_2k = t(v_i) + h_p Z and common-region centroids s_2k+1 = I(v_i, v_j) + h_p Z of the
// chosen path, then smoothed by an optimisation (the paper cites [6]; ours):
//   minimise  sum |p_i+1 - p_i|^2 / h  +  w_c sum |p_i-1 - 2 p_i + p_i+1|^2 / h^3
//           + w_a sum h |p_i - a_i|^2                 (length, curvature, fidelity)
//   subject to  plan distance to every wall/obstacle point in the body band >= c
//               (band: height above the sample's surface in [low, high] and at least
//               `low` above S^O's surface under the point, so the treads and risers of the
//               flight being walked are not obstacles; walls, handrails, bins are),
//               plan distance to S^O <= r(q) - c      (stay in the tube of node discs)
// over plan positions p_i sampled every h = max(spacing, 0.2 m) along S^O (a_i: the
// sample on S^O, q: the nearest point of S^O, r(q): the node radius interpolated
// there, c = half_width + margin). Solved by a penalty method: each iteration one
// banded Cholesky solve with penalties on the normal component of the active
// (linearised) constraints, so samples slide along walls; then a projection onto the
// constraints. Obstacle normals point toward S^O's side, so a sample is never pushed
// through a wall. The obstacle points are searched with a kd-tree in plan. Output: pelvis positions at a fixed
// spacing with headings and the surface height under each. Deterministic.
#include <cstdint>
#include <limits>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::route {

struct TrajectoryOptions {
  float pelvis_height_m = 0.9f;      // h_p, metres, (0, 3]: heel-to-pelvis height
  float spacing_m = 0.1f;            // metres, [0.01, 5]: distance between output samples
  float half_width_m = 0.25f;        // metres, [0, 2]: half the body's width (shoulders)
  float margin_m = 0.1f;             // metres, [0, 2]: extra clearance kept from obstacles
  float obstacle_band_low_m = 0.25f; // metres above the sample's surface (and above the route's
                                     // surface under the point) from which points count
  float obstacle_band_high_m = 2.0f; // ... up to which (> low): the body's height band
  float curvature_weight_m2 = 0.5f;  // w_c, m^2, >= 0: larger rounds corners more widely
  float fidelity_weight = 1.0f;      // w_a, 1/m^2, >= 0: pull toward the initial S^O (keeps the
                                     // first solves near the corridor; 0.01 hugs walls)
  std::int32_t iterations = 20;      // [1, 1000]: penalty iterations
};

struct TrajectoryResult {
  std::vector<float> initial_points;  // K x 3: S^O before smoothing, pelvis height (K = 2n-1)
  std::vector<float> positions;       // N x 3: pelvis positions every spacing_m (last step shorter)
  std::vector<float> headings;        // N x 3: unit walking direction in plan (z = 0)
  std::vector<float> heading_deg;     // N: atan2(y, x) of the heading, degrees in (-180, 180]
  std::vector<float> surface_height;  // N: z of the walk surface under each sample (metres)
  double length_m = 0;                // along positions (3-D)
  double initial_length_m = 0;        // along initial_points (3-D)
  // Plan distance from the samples to the nearest obstacle point of the body band, looked
  // for within half_width + margin + 0.5 m; +inf when none is that close.
  float min_clearance_m = std::numeric_limits<float>::infinity();
  std::int32_t tight_samples = 0;     // samples closer than half_width + margin (too narrow)
};

// path: node ids (consecutive ones adjacent). obstacle_points: M x 3 (null with M = 0).
TrajectoryResult walking_trajectory(const env::NavGraph& graph, const std::int32_t* path,
                                    std::size_t path_length, const float* obstacle_points,
                                    std::size_t obstacle_count, const TrajectoryOptions& options);

}  // namespace asiswalk::route
