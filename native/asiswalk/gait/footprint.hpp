#pragma once
// A7 (method §4.3.1): the next subgoal x_t, the locomotion vector v and the next
// footprint x_f (heel placement of the swing leg).
//
//  * locomotion_target: when the pelvis has passed s_k of the trajectory S^O, the
//    subgoal is x_t = s_{k+2} and v = (x_t - x_c) / |x_t - x_c| (x_c the pelvis).
//    "Passed s_j" means the pelvis is on or beyond the plane through s_j normal to
//    the trajectory tangent there (s_{j+1} - s_{j-1}, one-sided at the ends).
//  * find_flat_footprint (flat, sloping or bumpy ground, Fig. 8a): a vertical
//    cylinder C_F of `radius`, centred at p_f = heel + w v_h (v_h: v made horizontal)
//    and spanning [heel z - height_below, heel z + height_above]; the walk-surface
//    points inside are split into clusters (points within link_distance in plan are
//    connected); x_f is the centroid of the largest cluster W_s (ties: the cluster
//    holding the lowest point index).
//  * find_stair_footprint (stairs, Fig. 8b): heel placed along the walking direction
//    so that on_tread_fraction (3/4, HUMOSIM) of the foot length L_f lies on the
//    tread: ascending (walking into the tread across its nosing) the heel overhangs
//    the nosing by L_f/4; descending (walking off the tread's nosing) the toe does.
//    The nosing is the tread's front edge: a point on it and the horizontal unit
//    vector u from the nosing into the tread (perpendicular to the edge).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct LocomotionTargetOptions {
  std::size_t lookahead = 2;  // x_t = s_{k + lookahead} (paper 2), >= 1
};

struct LocomotionTarget {
  std::size_t passed_index = 0;  // k
  std::size_t subgoal_index = 0; // min(k + lookahead, K - 1)
  Eigen::Vector3d subgoal = Eigen::Vector3d::Zero();    // x_t
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // v (3-D unit, as the paper)
  Eigen::Vector3d horizontal_direction = Eigen::Vector3d::Zero();  // v with z = 0, unit
  bool at_goal = false;  // the subgoal is the last point and the pelvis is within 1 mm of it
};

// trajectory: K x 3 pelvis positions s_i (double, metres), K >= 2; pelvis: x_c;
// from_index: the k found at the previous step (k never decreases).
LocomotionTarget locomotion_target(ConstDoubles trajectory, const Eigen::Vector3d& pelvis,
                                   std::size_t from_index = 0,
                                   const LocomotionTargetOptions& options = {});

struct FootprintSearchOptions {
  double radius = 0.08;          // metres, radius of C_F (> 0)
  double height_below = 0.25;    // metres, C_F extends this far below the heel height (>= 0)
  double height_above = 0.25;    // metres, and this far above (>= 0): about a stair riser
  double link_distance = 0.03;   // metres, plan distance joining points of one cluster (> 0)
  std::size_t min_points = 1;    // a largest cluster smaller than this: found = false
};

struct FootprintResult {
  bool found = false;
  Eigen::Vector3d footprint = Eigen::Vector3d::Zero();      // x_f, centroid of W_s
  Eigen::Vector3d search_centre = Eigen::Vector3d::Zero();  // p_f (heel height)
  std::size_t points_in_search = 0;  // |W inside C_F|
  std::size_t cluster_count = 0;
  std::vector<std::int32_t> cluster;  // indices of W_s into walk_surface, ascending
  double stride = 0.0;  // w' = horizontal distance from heel to x_f, metres
};

// walk_surface: (N, 3) float32 points W; heel: x_hs; direction: v (its horizontal
// part is used); stride: w (metres, >= 0).
FootprintResult find_flat_footprint(ConstPoints walk_surface, const Eigen::Vector3d& heel,
                                    const Eigen::Vector3d& direction, double stride,
                                    const FootprintSearchOptions& options = {});

struct StairFootprintOptions {
  double foot_length = 0.26;        // L_f, metres (> 0), heel to toe
  double on_tread_fraction = 0.75;  // share of L_f on the tread (HUMOSIM: 3/4), in (0, 1]
  double min_crossing_cos = 0.2;    // |v_h . u| below this (walking along the edge): not found
};

struct StairFootprintResult {
  bool found = false;
  bool ascending = false;   // v_h . u > 0
  Eigen::Vector3d heel = Eigen::Vector3d::Zero();  // x_f, at the nosing's height
  Eigen::Vector3d toe = Eigen::Vector3d::Zero();   // heel + L_f v_h
  double on_tread_length = 0.0;  // metres of the heel-toe segment on the tread side
  double stride = 0.0;           // w' = horizontal distance from the current heel to x_f
};

// heel: current swing heel x_hs; direction: v; stride: w (the plan position along the
// nosing line follows heel + w v_h; the position across it follows the 3/4 rule);
// nosing_point: a point of the target tread's nosing (its z is the tread height);
// into_tread: horizontal direction from the nosing into the tread.
StairFootprintResult find_stair_footprint(const Eigen::Vector3d& heel,
                                          const Eigen::Vector3d& direction, double stride,
                                          const Eigen::Vector3d& nosing_point,
                                          const Eigen::Vector3d& into_tread,
                                          const StairFootprintOptions& options = {});

}  // namespace asiswalk::gait
