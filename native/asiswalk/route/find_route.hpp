#pragma once
// The macro-level simulation of method §4.2 in one call: snap start and goal to nodes
// v_s, v_g, choose the path (Eq. 1) among V^W by DFS and/or A*/Yen under the user's
// constraints, and build the smoothed pelvis trajectory S^O along it.
// An unreachable goal is an outcome: `failure` and `message` say why (naming the
// point or the components); throw_if_failed turns it into RouteError.
#include <cstdint>
#include <string>

#include "asiswalk/env/nav_graph.hpp"
#include "asiswalk/progress.hpp"
#include "asiswalk/route/all_simple_paths.hpp"
#include "asiswalk/route/best_paths.hpp"
#include "asiswalk/route/components.hpp"
#include "asiswalk/route/constraints.hpp"
#include "asiswalk/route/route_error.hpp"
#include "asiswalk/route/snap.hpp"
#include "asiswalk/route/trajectory.hpp"

namespace asiswalk::route {

enum class PathMethod : std::int32_t {
  Auto = 0,        // the paper's DFS over V^W; when it hits its bound, A*/Yen choose instead
  DepthFirst = 1,  // the paper's DFS only (the choice may be incomplete when bound_hit)
  AStar = 2,       // A* and Yen only (no enumeration; path_count = paths returned)
};

struct RouteOptions {
  RouteConstraints constraints;
  PathPreference preference;
  PathMethod method = PathMethod::Auto;
  std::int64_t max_paths = 100000;   // >= 1: DFS bound on |V^W|
  double time_limit_s = 1.0;         // seconds, > 0: DFS bound on time
  std::int32_t k_alternatives = 3;   // [0, 99]: ranked alternatives besides the chosen path
  SnapOptions snap;
  TrajectoryOptions trajectory;
  bool with_trajectory = true;       // false: paths only
};

struct RouteResult {
  RouteFailure failure = RouteFailure::None;
  std::string message;                       // why, when failure != None
  SnapResult start, goal;
  ComponentSummary start_component, goal_component;  // of the allowed graph (Disconnected)
  bool separated_by_constraints = false;     // connected without the constraints
  PathsResult paths;                         // paths[0] = V^P, then the alternatives
  PathMethod method_used = PathMethod::Auto;
  std::int64_t dfs_path_count = -1;          // |V^W| found by the DFS (-1: not run)
  bool bound_hit = false;                    // the DFS stopped at max_paths or time_limit_s
  TrajectoryResult trajectory;               // along paths[0] (empty when failed or disabled)
};

// obstacle_points: M x 3 walls/obstacles; surface_points: K x 3 walk-surface points (both
// may be null with count 0; without surface points "off the walk surface" is measured to
// the nodes).
RouteResult find_route(const env::NavGraph& graph, const float* obstacle_points,
                       std::size_t obstacle_count, const float start[3], const float goal[3],
                       const RouteOptions& options, Progress* progress = nullptr,
                       const float* surface_points = nullptr, std::size_t surface_count = 0);

// Throws RouteError(result.failure, result.message) when the route failed.
void throw_if_failed(const RouteResult& result);

}  // namespace asiswalk::route
