#include "asiswalk/route/find_route.hpp"

#include <cstdio>
#include <string>

namespace asiswalk::route {

const char* failure_name(RouteFailure f) {
  switch (f) {
    case RouteFailure::None: return "none";
    case RouteFailure::StartOffSurface: return "start_off_surface";
    case RouteFailure::GoalOffSurface: return "goal_off_surface";
    case RouteFailure::StartInObstacle: return "start_in_obstacle";
    case RouteFailure::GoalInObstacle: return "goal_in_obstacle";
    case RouteFailure::StartExcluded: return "start_excluded";
    case RouteFailure::GoalExcluded: return "goal_excluded";
    case RouteFailure::Disconnected: return "disconnected";
  }
  return "unknown";
}

namespace {

std::string fmt(const char* format, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}
std::string xyz(const float* p) { return fmt("(%.2f, %.2f, %.2f)", p[0], p[1], p[2]); }
std::string xyz(const std::array<float, 3>& p) { return xyz(p.data()); }
std::string num(double x) { char buf[32]; std::snprintf(buf, sizeof buf, "%.2f", x); return buf; }

std::string describe_component(const ComponentSummary& c) {
  return "component " + std::to_string(c.id) + " (" + std::to_string(c.node_count) + " nodes, box " +
         xyz(c.bbox_min) + " to " + xyz(c.bbox_max) + ", centroid " + xyz(c.centroid) + ")";
}

// Why the constraints exclude a node, in words.
std::string exclusion(const env::NavGraph& g, std::int32_t v, const RouteConstraints& c) {
  std::string why;
  auto add = [&](const std::string& s) { why += (why.empty() ? "" : ", ") + s; };
  if (c.step_free && g.node_kind[v] == static_cast<std::int32_t>(env::NodeKind::StairTread))
    add("a stair tread (step_free)");
  if (g.node_slope_deg[v] > c.max_slope_deg)
    add("slope " + num(g.node_slope_deg[v]) + " deg > max_slope_deg " + num(c.max_slope_deg));
  if (2 * g.node_radius[v] < c.min_clear_width_m)
    add("clear width " + num(2 * g.node_radius[v]) + " m < min_clear_width_m " + num(c.min_clear_width_m));
  return why.empty() ? "excluded" : why;
}

bool snap_end(const env::NavGraph& g, const AllowedGraph& allowed, const float* obstacles, std::size_t m,
              const float* surface, std::size_t k, const float* point, const RouteOptions& o, bool is_start,
              SnapResult& snap, RouteResult& r) {
  snap = snap_to_graph(g, allowed.node_ok.data(), obstacles, m, point, o.snap, surface, k);
  const std::string who = is_start ? "start" : "goal";
  switch (snap.outcome) {
    case SnapOutcome::Snapped: return true;
    case SnapOutcome::OffSurface:
      r.failure = is_start ? RouteFailure::StartOffSurface : RouteFailure::GoalOffSurface;
      if (surface && k > 0 && snap.surface_distance_m <= o.snap.max_distance_m) {
        r.message = who + " " + xyz(point) + " is on the walk surface but no usable graph node is within " +
                    "node_reach_m = " + num(o.snap.node_reach_m) + " m of it";
        return false;
      }
      if (surface && k > 0) {
        r.message = who + " " + xyz(point) + " is not on a walk surface: the nearest walk-surface point is " +
                    num(snap.surface_distance_m) + " m away, more than max_snap_distance_m = " +
                    num(o.snap.max_distance_m);
        return false;
      }
      r.message = who + " " + xyz(point) + " is not on a walk surface: the nearest graph node" +
                  (snap.nearest_node >= 0
                       ? " (" + std::to_string(snap.nearest_node) + " at " +
                             xyz(&g.node_position[3 * snap.nearest_node]) + ") is " +
                             num(snap.nearest_distance_m) + " m away"
                       : " does not exist (empty graph)") +
                  ", more than max_snap_distance_m = " + num(o.snap.max_distance_m);
      return false;
    case SnapOutcome::InsideObstacle:
      r.failure = is_start ? RouteFailure::StartInObstacle : RouteFailure::GoalInObstacle;
      r.message = who + " " + xyz(point) +
                  " is inside a wall or obstacle: the straight line from it to each walk-surface node "
                  "within " + num(o.snap.max_distance_m) + " m crosses wall/obstacle points";
      return false;
    case SnapOutcome::Excluded:
      r.failure = is_start ? RouteFailure::StartExcluded : RouteFailure::GoalExcluded;
      r.message = who + " " + xyz(point) + " is only near nodes the constraints exclude: node " +
                  std::to_string(snap.nearest_node) + " at " + xyz(&g.node_position[3 * snap.nearest_node]) +
                  " is " + exclusion(g, snap.nearest_node, o.constraints);
      return false;
  }
  return false;
}

}  // namespace

RouteResult find_route(const env::NavGraph& g, const float* obstacles, std::size_t m, const float start[3],
                       const float goal[3], const RouteOptions& o, Progress* progress,
                       const float* surface, std::size_t k) {
  check_nav_graph(g);
  check_preference(o.preference);
  if (o.k_alternatives < 0 || o.k_alternatives > 99) throw ParameterError("k_alternatives", "must be in [0, 99]");
  if (o.max_paths < 1) throw ParameterError("max_paths", "must be >= 1");
  if (!(o.time_limit_s > 0)) throw ParameterError("time_limit_s", "must be > 0 s");
  RouteResult r;
  const AllowedGraph allowed = apply_constraints(g, o.constraints);
  if (!snap_end(g, allowed, obstacles, m, surface, k, start, o, true, r.start, r) ||
      !snap_end(g, allowed, obstacles, m, surface, k, goal, o, false, r.goal, r))
    return r;
  report(progress, 0.05, "snap");
  const std::int32_t s = r.start.node, t = r.goal.node;
  const GraphComponents comps = connected_components(g, allowed.node_ok.data(), allowed.edge_ok.data());
  if (comps.node_component[s] != comps.node_component[t]) {
    r.failure = RouteFailure::Disconnected;
    r.start_component = summarise_component(g, comps, comps.node_component[s]);
    r.goal_component = summarise_component(g, comps, comps.node_component[t]);
    const GraphComponents all = connected_components(g, nullptr, nullptr);
    r.separated_by_constraints = all.node_component[s] == all.node_component[t];
    r.message = std::string("start and goal are not connected") +
                (r.separated_by_constraints ? " under the constraints (step_free, max_slope_deg, "
                                              "min_clear_width_m, max_step_height_m)"
                                            : " by the navigation graph") +
                ": start node " + std::to_string(s) + " is in " + describe_component(r.start_component) +
                ", goal node " + std::to_string(t) + " is in " + describe_component(r.goal_component);
    return r;
  }
  const std::int32_t ranked = o.k_alternatives + 1;
  if (o.method != PathMethod::AStar) {
    AllPathsOptions dfs;
    dfs.preference = o.preference;
    dfs.max_paths = o.max_paths;
    dfs.time_limit_s = o.time_limit_s;
    dfs.keep = ranked;
    r.paths = all_simple_paths(g, allowed, s, t, dfs, progress);
    r.dfs_path_count = r.paths.path_count;
    r.bound_hit = r.paths.bound_hit;
    r.method_used = PathMethod::DepthFirst;
  }
  if (o.method == PathMethod::AStar || (o.method == PathMethod::Auto && r.bound_hit)) {
    BestPathsOptions best;
    best.preference = o.preference;
    best.k = ranked;
    PathsResult astar = best_paths(g, allowed, s, t, best);
    if (o.method == PathMethod::Auto) {  // keep the DFS's count and bound flags
      astar.path_count = r.paths.path_count;
      astar.bound_hit = r.paths.bound_hit;
      astar.count_bound_hit = r.paths.count_bound_hit;
      astar.time_bound_hit = r.paths.time_bound_hit;
      astar.elapsed_s += r.paths.elapsed_s;
    }
    r.paths = std::move(astar);
    r.method_used = PathMethod::AStar;
  }
  report(progress, 0.6, "paths");
  if (o.with_trajectory && !r.paths.paths.empty()) {
    const auto& nodes = r.paths.paths.front().nodes;
    r.trajectory = walking_trajectory(g, nodes.data(), nodes.size(), obstacles, m, o.trajectory);
  }
  report(progress, 1.0, "trajectory");
  return r;
}

void throw_if_failed(const RouteResult& r) {
  if (r.failure != RouteFailure::None) throw RouteError(r.failure, r.message);
}

}  // namespace asiswalk::route
