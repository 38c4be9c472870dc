#pragma once
// Which nodes and edges of the navigation graph a person may use (issue 5, item 3):
// step-free, maximum slope, minimum clear width, maximum step height. The result
// is a pair of masks that every search in route/ takes.
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::route {

struct RouteConstraints {
  // No StairTread node and no edge whose unexplained rise exceeds step_free_max_rise_m
  // (a wheelchair or walker user).
  bool step_free = false;
  // Metres, [0, 1]: level change tolerated step-free (a door sill).
  float step_free_max_rise_m = 0.02f;
  // Degrees, [0, 90]: nodes whose running slope node_slope_deg exceeds it are excluded.
  float max_slope_deg = 90.0f;
  // Metres, >= 0: nodes whose clear width 2 * node_radius is below it are excluded.
  float min_clear_width_m = 0.0f;
  // Metres, >= 0: edges whose unexplained rise exceeds it are excluded.
  float max_step_height_m = 0.25f;
};

// The rise of a directed edge that the slope of its end nodes does not explain:
// max(0, |rise| - horizontal length * tan(max slope of the two nodes)). On a ramp
// consecutive nodes differ in height without a step; on stairs (flat treads) the
// whole riser counts.
float unexplained_rise(const env::NavGraph& graph, std::int32_t from, std::int32_t edge);

struct AllowedGraph {
  std::vector<std::uint8_t> node_ok;  // V, 1 = usable
  std::vector<std::uint8_t> edge_ok;  // E2 (directed entries), 1 = usable (and both ends usable)
};

// Throws ParameterError when an option is out of its limits.
void check_constraints(const RouteConstraints& constraints);

// Throws ParameterError("nav_graph.<field>", ...) when the arrays are inconsistent
// (sizes, indptr not monotone, an index out of range, a non-finite position).
void check_nav_graph(const env::NavGraph& graph);

AllowedGraph apply_constraints(const env::NavGraph& graph, const RouteConstraints& constraints);

}  // namespace asiswalk::route
