#include "asiswalk/route/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk::route {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void require_size(std::size_t got, std::size_t want, const char* field) {
  if (got != want)
    throw ParameterError(std::string("nav_graph.") + field,
                         "expected " + std::to_string(want) + " values, got " + std::to_string(got));
}
}  // namespace

float unexplained_rise(const env::NavGraph& graph, std::int32_t from, std::int32_t edge) {
  const std::int32_t to = graph.indices[edge];
  const double rise = std::fabs(graph.edge_rise[edge]);
  const double length = graph.edge_length[edge];
  const double horizontal = std::sqrt(std::max(0.0, length * length - rise * rise));
  const double slope = std::max(graph.node_slope_deg[from], graph.node_slope_deg[to]);
  const double explained = horizontal * std::tan(std::clamp(slope, 0.0, 89.0) * kDegToRad);
  return static_cast<float>(std::max(0.0, rise - explained));
}

void check_constraints(const RouteConstraints& c) {
  if (!(c.step_free_max_rise_m >= 0 && c.step_free_max_rise_m <= 1))
    throw ParameterError("step_free_max_rise_m", "must be in [0, 1] m");
  if (!(c.max_slope_deg >= 0 && c.max_slope_deg <= 90))
    throw ParameterError("max_slope_deg", "must be in [0, 90] degrees");
  if (!(c.min_clear_width_m >= 0 && std::isfinite(c.min_clear_width_m)))
    throw ParameterError("min_clear_width_m", "must be a finite value >= 0 m");
  if (!(c.max_step_height_m >= 0))
    throw ParameterError("max_step_height_m", "must be >= 0 m");
}

void check_nav_graph(const env::NavGraph& g) {
  const std::size_t v = g.node_radius.size();
  require_size(g.node_position.size(), 3 * v, "node_position");
  require_size(g.node_step_height.size(), v, "node_step_height");
  require_size(g.node_surface.size(), v, "node_surface");
  require_size(g.node_kind.size(), v, "node_kind");
  require_size(g.node_slope_deg.size(), v, "node_slope_deg");
  require_size(g.indptr.size(), v + 1, "indptr");
  if (g.indptr[0] != 0) throw ParameterError("nav_graph.indptr", "must start at 0");
  for (std::size_t i = 0; i < v; ++i)
    if (g.indptr[i + 1] < g.indptr[i])
      throw ParameterError("nav_graph.indptr", "decreases at node " + std::to_string(i));
  const std::size_t e = g.indices.size();
  require_size(static_cast<std::size_t>(g.indptr[v]), e, "indices");
  require_size(g.edge_region_centroid.size(), 3 * e, "edge_region_centroid");
  require_size(g.edge_length.size(), e, "edge_length");
  require_size(g.edge_rise.size(), e, "edge_rise");
  for (std::size_t j = 0; j < e; ++j)
    if (g.indices[j] < 0 || static_cast<std::size_t>(g.indices[j]) >= v)
      throw ParameterError("nav_graph.indices", "entry " + std::to_string(j) + " = " +
                                                    std::to_string(g.indices[j]) + " is not a node");
  for (float x : g.node_position)
    if (!std::isfinite(x)) throw ParameterError("nav_graph.node_position", "has a non-finite value");
  for (float x : g.edge_length)
    if (!(x >= 0) || !std::isfinite(x))
      throw ParameterError("nav_graph.edge_length", "must be finite and >= 0");
}

AllowedGraph apply_constraints(const env::NavGraph& g, const RouteConstraints& c) {
  check_constraints(c);
  const std::size_t v = g.node_count();
  AllowedGraph out;
  out.node_ok.assign(v, 1);
  out.edge_ok.assign(g.directed_edge_count(), 1);
  for (std::size_t i = 0; i < v; ++i) {
    bool ok = true;
    if (c.step_free && g.node_kind[i] == static_cast<std::int32_t>(env::NodeKind::StairTread)) ok = false;
    if (g.node_slope_deg[i] > c.max_slope_deg) ok = false;
    if (2.0f * g.node_radius[i] < c.min_clear_width_m) ok = false;
    out.node_ok[i] = ok;
  }
  for (std::size_t i = 0; i < v; ++i) {
    for (std::int32_t j = g.indptr[i]; j < g.indptr[i + 1]; ++j) {
      const std::int32_t k = g.indices[j];
      bool ok = out.node_ok[i] && out.node_ok[k] && k != static_cast<std::int32_t>(i);
      if (ok) {
        const float step = unexplained_rise(g, static_cast<std::int32_t>(i), j);
        if (step > c.max_step_height_m) ok = false;
        if (c.step_free && step > c.step_free_max_rise_m) ok = false;
      }
      out.edge_ok[j] = ok;
    }
  }
  return out;
}

}  // namespace asiswalk::route
