#pragma once
// Start and goal (method §4.2: "the user is asked to input start and goal positions
// as a start node v_s and a goal node v_g"): a 3-D point snapped to the nearest usable
// graph node it can see. A point more than max_distance_m from the walk surface is off
// it: measured to the walk-surface points when they are given (a room's corner is on the
// surface though far from the medial-axis nodes; nodes up to node_reach_m away are then
// tried), else to the nodes. A point whose nearby nodes are all behind wall/obstacle
// points (the straight line to each crosses them) is inside a wall or obstacle.
#include <cstdint>
#include <limits>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::route {

struct SnapOptions {
  float max_distance_m = 1.0f;        // metres, > 0: farthest a point may be from a node
  float wall_clearance_m = 0.05f;     // metres, >= 0: a line closer than this to an obstacle point is blocked
  float wall_band_low_m = 0.25f;      // metres: obstacle points count from this height above the node ...
  float wall_band_high_m = 2.0f;      // ... up to this height (body height band)
  std::int32_t candidates = 8;        // >= 1: nearest nodes tried before "inside an obstacle"
  float node_reach_m = 4.0f;          // metres, >= max_distance_m: with surface points, nodes tried up to this far
  // Metres, >= 0: a usable node is taken only if it is at most this much farther than the
  // nearest node of the whole graph; else the point stands on a part the constraints
  // exclude (a start on a stair tread with step_free is an error, not a jump to the floor).
  float excluded_tolerance_m = 0.3f;
};

enum class SnapOutcome : std::int32_t { Snapped = 0, OffSurface, InsideObstacle, Excluded };

struct SnapResult {
  SnapOutcome outcome = SnapOutcome::OffSurface;
  std::int32_t node = -1;            // snapped node (Snapped), else -1
  float distance_m = std::numeric_limits<float>::infinity();      // to `node`
  std::int32_t nearest_node = -1;    // nearest node of the whole graph, usable or not
  float nearest_distance_m = std::numeric_limits<float>::infinity();
  float surface_distance_m = std::numeric_limits<float>::infinity();  // to the walk surface
};

// node_ok: V flags (null: all usable). obstacle_points: M x 3, surface_points: K x 3 walk-
// surface points (either may be null with count 0).
SnapResult snap_to_graph(const env::NavGraph& graph, const std::uint8_t* node_ok,
                         const float* obstacle_points, std::size_t obstacle_count,
                         const float point[3], const SnapOptions& options,
                         const float* surface_points = nullptr, std::size_t surface_count = 0);

}  // namespace asiswalk::route
