// Bindings for native/asiswalk/route/: find_route, route_paths, walking_trajectory.
// Graphs arrive as a mapping (or an object with attributes) of the NavGraph field names
// with exact dtypes (the Python layer converts); options as a dict of RouteOptions names.
#include <pybind11/stl.h>

#include <set>
#include <string>

#include "arrays.hpp"
#include "progress.hpp"
#include "asiswalk/route/find_route.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;
using namespace asiswalk::route;

namespace {

py::object field(const py::handle& graph, const char* name) {
  if (py::isinstance<py::dict>(graph)) {
    auto d = py::reinterpret_borrow<py::dict>(graph);
    if (!d.contains(name)) throw ParameterError(std::string("nav_graph.") + name, "is missing");
    return d[name];
  }
  if (!py::hasattr(graph, name)) throw ParameterError(std::string("nav_graph.") + name, "is missing");
  return graph.attr(name);
}

template <class T>
std::vector<T> copy_field(const py::handle& graph, const char* name, std::size_t cols) {
  const auto view = view_rows<T>(field(graph, name), cols, std::string("nav_graph.") + name);
  return std::vector<T>(view.data, view.data + view.rows * std::max<std::size_t>(cols, 1));
}

env::NavGraph graph_from(const py::handle& g) {
  env::NavGraph out;
  out.node_position = copy_field<float>(g, "node_position", 3);
  out.node_radius = copy_field<float>(g, "node_radius", 0);
  out.node_step_height = copy_field<float>(g, "node_step_height", 0);
  out.node_surface = copy_field<std::int32_t>(g, "node_surface", 0);
  out.node_kind = copy_field<std::int32_t>(g, "node_kind", 0);
  out.node_slope_deg = copy_field<float>(g, "node_slope_deg", 0);
  out.indptr = copy_field<std::int32_t>(g, "indptr", 0);
  out.indices = copy_field<std::int32_t>(g, "indices", 0);
  out.edge_region_centroid = copy_field<float>(g, "edge_region_centroid", 3);
  out.edge_length = copy_field<float>(g, "edge_length", 0);
  out.edge_rise = copy_field<float>(g, "edge_rise", 0);
  if (out.indptr.empty()) throw ParameterError("nav_graph.indptr", "is empty (expected V+1 entries)");
  route::check_nav_graph(out);
  return out;
}

RowsView<float> points_from(const py::handle& obj, const char* name) {
  if (obj.is_none()) return {};
  return view_rows<float>(obj, 3, name);
}

std::array<float, 3> point_from(const py::handle& obj, const char* name) {
  const auto v = view_rows<float>(obj, 0, name);
  if (v.rows != 3) throw ParameterError(name, "expected 3 coordinates (x, y, z)");
  return {v.data[0], v.data[1], v.data[2]};
}

// RouteOptions from a dict of the Python RouteOptions field names; unknown keys are errors.
RouteOptions options_from(const py::dict& d) {
  RouteOptions o;
  static const std::set<std::string> known = {
      "beta", "step_free", "step_free_max_rise_m", "max_slope_deg", "min_clear_width_m",
      "max_step_height_m", "max_paths", "time_limit_s", "k_alternatives", "pelvis_height_m",
      "spacing_m", "margin_m", "half_width_m", "method", "max_snap_distance_m", "wall_clearance_m",
      "excluded_tolerance_m", "node_reach_m", "open_radius_m", "tight_radius_m", "curvature_weight_m2",
      "fidelity_weight", "iterations", "obstacle_band_low_m", "obstacle_band_high_m",
      "with_trajectory"};
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (!known.count(key)) throw ParameterError(key, "is not a route option");
  }
  auto get = [&](const char* key, auto& target) {
    if (d.contains(key)) target = d[key].cast<std::decay_t<decltype(target)>>();
  };
  if (d.contains("beta")) {
    const auto beta = d["beta"].cast<std::vector<float>>();
    if (beta.size() != 2) throw ParameterError("beta", "expected two values [β1, β2]");
    o.preference.beta_distance = beta[0];
    o.preference.beta_narrowness = beta[1];
  }
  get("step_free", o.constraints.step_free);
  get("step_free_max_rise_m", o.constraints.step_free_max_rise_m);
  get("max_slope_deg", o.constraints.max_slope_deg);
  get("min_clear_width_m", o.constraints.min_clear_width_m);
  get("max_step_height_m", o.constraints.max_step_height_m);
  get("max_paths", o.max_paths);
  get("time_limit_s", o.time_limit_s);
  get("k_alternatives", o.k_alternatives);
  get("pelvis_height_m", o.trajectory.pelvis_height_m);
  get("spacing_m", o.trajectory.spacing_m);
  get("margin_m", o.trajectory.margin_m);
  get("half_width_m", o.trajectory.half_width_m);
  get("curvature_weight_m2", o.trajectory.curvature_weight_m2);
  get("fidelity_weight", o.trajectory.fidelity_weight);
  get("iterations", o.trajectory.iterations);
  get("obstacle_band_low_m", o.trajectory.obstacle_band_low_m);
  get("obstacle_band_high_m", o.trajectory.obstacle_band_high_m);
  get("max_snap_distance_m", o.snap.max_distance_m);
  get("wall_clearance_m", o.snap.wall_clearance_m);
  get("excluded_tolerance_m", o.snap.excluded_tolerance_m);
  get("node_reach_m", o.snap.node_reach_m);
  o.snap.wall_band_low_m = o.trajectory.obstacle_band_low_m;
  o.snap.wall_band_high_m = o.trajectory.obstacle_band_high_m;
  get("open_radius_m", o.preference.open_radius_m);
  get("tight_radius_m", o.preference.tight_radius_m);
  get("with_trajectory", o.with_trajectory);
  if (d.contains("method")) {
    const std::string m = py::str(d["method"]);
    if (m == "auto") o.method = PathMethod::Auto;
    else if (m == "dfs") o.method = PathMethod::DepthFirst;
    else if (m == "astar") o.method = PathMethod::AStar;
    else throw ParameterError("method", "expected 'auto', 'dfs' or 'astar', got '" + m + "'");
  }
  return o;
}

const char* method_name(PathMethod m) {
  return m == PathMethod::AStar ? "astar" : m == PathMethod::DepthFirst ? "dfs" : "auto";
}

py::dict paths_dict(PathsResult&& r) {
  py::list paths;
  for (auto& p : r.paths) {
    py::dict d;
    const auto n = static_cast<py::ssize_t>(p.nodes.size());
    d["nodes"] = to_numpy(std::move(p.nodes), {n});
    d["length_m"] = p.cost.length_m;
    d["narrow_length_m"] = p.cost.narrow_length_m;
    d["weighted_cost"] = p.weighted;
    d["cost"] = to_numpy(std::vector<float>{p.cost_vector[0], p.cost_vector[1]}, {2});
    paths.append(d);
  }
  py::dict out;
  out["paths"] = paths;
  out["path_count"] = r.path_count;
  out["bound_hit"] = r.bound_hit;
  out["count_bound_hit"] = r.count_bound_hit;
  out["time_bound_hit"] = r.time_bound_hit;
  out["normaliser_m"] = r.normaliser_m;
  out["elapsed_s"] = r.elapsed_s;
  return out;
}

py::dict trajectory_dict(TrajectoryResult&& t) {
  py::dict d;
  const auto k = static_cast<py::ssize_t>(t.initial_points.size() / 3);
  const auto n = static_cast<py::ssize_t>(t.heading_deg.size());
  d["initial_points"] = to_numpy(std::move(t.initial_points), {k, 3});
  d["positions"] = to_numpy(std::move(t.positions), {n, 3});
  d["headings"] = to_numpy(std::move(t.headings), {n, 3});
  d["heading_deg"] = to_numpy(std::move(t.heading_deg), {n});
  d["surface_height"] = to_numpy(std::move(t.surface_height), {n});
  d["length_m"] = t.length_m;
  d["initial_length_m"] = t.initial_length_m;
  d["min_clearance_m"] = t.min_clearance_m;
  d["tight_samples"] = t.tight_samples;
  return d;
}

py::object component_dict(const ComponentSummary& c) {
  if (c.id < 0) return py::none();
  py::dict d;
  d["id"] = c.id;
  d["node_count"] = c.node_count;
  d["bbox_min"] = py::make_tuple(c.bbox_min[0], c.bbox_min[1], c.bbox_min[2]);
  d["bbox_max"] = py::make_tuple(c.bbox_max[0], c.bbox_max[1], c.bbox_max[2]);
  d["centroid"] = py::make_tuple(c.centroid[0], c.centroid[1], c.centroid[2]);
  return d;
}

}  // namespace

void bind_route(py::module_& m) {
  // C++ RouteError -> <package>.core.errors.RouteError (found through this module's name,
  // so it works as asiswalk or as a Blender extension bl_ext.<repo>.asiswalk).
  static std::string* package = new std::string();  // leaked on purpose, like errors.cpp's table
  const std::string module_name = py::str(m.attr("__name__"));
  *package = module_name.substr(0, module_name.rfind('.'));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const RouteError& e) {
      py::object cls = py::module_::import((*package + ".core.errors").c_str()).attr("RouteError");
      py::object exc = cls(e.what(), py::arg("reason") = failure_name(e.reason()));
      PyErr_SetObject(cls.ptr(), exc.ptr());
    }
  });

  m.def(
      "find_route",
      [](py::object graph, py::object obstacle_points, py::object start, py::object goal,
         py::dict options, bool raise_errors, py::object progress, py::object walk_surface_points) {
        const env::NavGraph g = graph_from(graph);
        const auto obstacles = points_from(obstacle_points, "obstacle_points");
        const auto surface = points_from(walk_surface_points, "walk_surface_points");
        const auto s = point_from(start, "start");
        const auto t = point_from(goal, "goal");
        const RouteOptions o = options_from(options);
        auto prog = make_progress(progress);
        RouteResult r;
        {
          py::gil_scoped_release release;
          r = route::find_route(g, obstacles.data, obstacles.rows, s.data(), t.data(), o, prog.get(),
                                surface.data, surface.rows);
        }
        if (raise_errors) throw_if_failed(r);
        py::dict out = paths_dict(std::move(r.paths));
        out["failure"] = failure_name(r.failure);
        out["message"] = r.message;
        out["start_node"] = r.start.node;
        out["goal_node"] = r.goal.node;
        out["start_distance_m"] = r.start.distance_m;
        out["goal_distance_m"] = r.goal.distance_m;
        out["start_component"] = component_dict(r.start_component);
        out["goal_component"] = component_dict(r.goal_component);
        out["separated_by_constraints"] = r.separated_by_constraints;
        out["method_used"] = method_name(r.method_used);
        out["dfs_path_count"] = r.dfs_path_count;
        out["bound_hit"] = r.bound_hit;
        out["trajectory"] = r.trajectory.positions.empty() && r.trajectory.initial_points.empty()
                                ? py::object(py::none())
                                : py::object(trajectory_dict(std::move(r.trajectory)));
        return out;
      },
      py::arg("graph"), py::arg("obstacle_points"), py::arg("start"), py::arg("goal"),
      py::arg("options") = py::dict(), py::arg("raise_errors") = true, py::arg("progress") = py::none(),
      py::arg("walk_surface_points") = py::none(),
      "Method §4.2: snap start/goal (float32 (3,)), choose the path by Eq. 1 (DFS and/or A*/Yen)\n"
      "under the constraints, smooth the trajectory S^O. graph: mapping of NavGraph arrays;\n"
      "obstacle_points: (M, 3) float32 or None; walk_surface_points: (K, 3) float32 or None;\n"
      "options: dict of RouteOptions fields.\n"
      "Raises RouteError when unreachable (raise_errors=False returns failure/message instead).");

  m.def(
      "route_paths",
      [](py::object graph, std::int32_t start_node, std::int32_t goal_node, py::dict options) {
        const env::NavGraph g = graph_from(graph);
        const RouteOptions o = options_from(options);
        py::gil_scoped_release release;
        const AllowedGraph allowed = apply_constraints(g, o.constraints);
        PathsResult r;
        if (o.method == PathMethod::AStar) {
          BestPathsOptions b;
          b.preference = o.preference;
          b.k = o.k_alternatives + 1;
          r = best_paths(g, allowed, start_node, goal_node, b);
        } else {
          AllPathsOptions a;
          a.preference = o.preference;
          a.max_paths = o.max_paths;
          a.time_limit_s = o.time_limit_s;
          a.keep = o.k_alternatives + 1;
          r = all_simple_paths(g, allowed, start_node, goal_node, a);
        }
        py::gil_scoped_acquire gil;
        return paths_dict(std::move(r));
      },
      py::arg("graph"), py::arg("start_node"), py::arg("goal_node"), py::arg("options") = py::dict(),
      "Ranked paths between two node ids: method 'dfs' (all simple paths, Eq. 1) or 'astar' (A*, Yen).");

  m.def(
      "walking_trajectory",
      [](py::object graph, py::object path, py::object obstacle_points, py::dict options) {
        const env::NavGraph g = graph_from(graph);
        const auto nodes = view_rows<std::int32_t>(path, 0, "path");
        const auto obstacles = points_from(obstacle_points, "obstacle_points");
        const RouteOptions o = options_from(options);
        TrajectoryResult t;
        {
          py::gil_scoped_release release;
          t = route::walking_trajectory(g, nodes.data, nodes.rows, obstacles.data, obstacles.rows, o.trajectory);
        }
        return trajectory_dict(std::move(t));
      },
      py::arg("graph"), py::arg("path"), py::arg("obstacle_points") = py::none(),
      py::arg("options") = py::dict(),
      "Smoothed pelvis trajectory S^O along a path of node ids (int32 (n,)).");
}

}  // namespace asiswalk::bindings
