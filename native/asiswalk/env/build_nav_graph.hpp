#pragma once
// Navigation graph G_N = (V, E, c, t) from the walk surfaces (method §3.3).
// Per walk surface W_k: project to the image I_k (cells with an obstacle point at
// body height above them are not free), fill small obstacle-free holes, thin to the
// medial axis (Zhang–Suen), prune boundary-noise spurs, place nodes on medial
// pixels; r(v) = min(plan distance to the nearest obstacle point of Q at body
// height, distance to the edge of I_k). Nodes of one surface are joined along the
// medial axis; surfaces at different heights (floor, threshold, landing, treads)
// are joined where their images touch within `connect_gap`, the height difference
// is at most `max_step_height` and the touching stretch is at least
// `min_passage_width` wide. Deterministic: surfaces in index order, medial pixels
// in row-major order.
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"
#include "asiswalk/progress.hpp"

namespace asiswalk::env {

struct NavGraphOptions {
  float cell_size = 0.05f;          // m, cell of the images I_k; (0.005, 1]
  float max_hole_area = 0.25f;      // m², obstacle-free holes up to this are filled; [0, 100]
  float node_spacing = 0.3f;        // m, greatest distance between neighbouring nodes; [cell, 10]
  float body_band_min = 0.1f;       // m above the surface where obstacles begin; [0, body_band_max)
  float body_band_max = 1.8f;       // m above the surface where they end (body height); (min, 5]
  float max_radius = 5.0f;          // m, cap on r(v) (open areas); > 0
  float max_step_height = 0.2f;     // m, walkable step h_v (human climb); [0, 1]
  float connect_gap = 0.12f;        // m, plan gap bridged between two surfaces' images; [0, 1]
  float min_passage_width = 0.5f;   // m, narrowest crossing between surfaces the body fits; [0, 10]
  float min_region_area = 0.04f;    // m², smaller pieces of an image get no nodes; >= 0
  float prune_factor = 1.5f;        // spurs shorter than prune_factor * r(junction) go; [0, 10]
  float slope_radius = 0.3f;        // m, neighbourhood of the local plane fit at a node; (0, 5]
  float ramp_min_slope_deg = 2.0f;  // degrees, steeper local slope makes a node Ramp; [0, 45]
};

struct NavGraphResult {
  NavGraph graph;
  // Indices into Q of the points that were obstacles at body height for some surface
  // (walls, bins, furniture), sorted ascending.
  std::vector<std::int32_t> obstacle_point_indices;
  std::size_t filled_hole_cells = 0;  // cells filled by the small-hole pass, all images
};

// points: Q, count x 3 float32 (metres). point_surface: count int32, surface index
// k >= 0 of W_k or -1 (not walk). surface_count: number of surfaces (> max label).
// surface_is_tread: empty, or surface_count flags (1 = stair tread: node_kind
// StairTread). Throws ParameterError on bad arguments; no walk surface gives an
// empty graph.
NavGraphResult build_nav_graph(const float* points, std::size_t count,
                               const std::int32_t* point_surface, std::int32_t surface_count,
                               const std::vector<std::uint8_t>& surface_is_tread,
                               const NavGraphOptions& options = {},
                               Progress* progress = nullptr);

// Checks options; throws ParameterError naming the field.
void validate(const NavGraphOptions& options);

}  // namespace asiswalk::env
