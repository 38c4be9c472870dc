#pragma once
// Tread boundary B_{m,n} of one stair step (method §3.4). PCA normals tilt near a
// tread's edges, so W_{m,n} misses the points along the real boundary; hence:
//   1. H_{m,n} = convex hull (in plan) of W_{m,n};
//   2. the kd-tree neighbours N_k in Q of each hull vertex p_k are added to W_{m,n}
//      (only those near the tread's height: a riser's top, a wall's foot); by default
//      also from points spaced along the hull's edges, since a straight edge has
//      vertices only at its ends (edge_sample_spacing = 0 gives the literal form);
//   3. B_{m,n} = convex hull of the enlarged W_{m,n};
//   4. Ramer–Douglas–Peucker reduces B_{m,n}'s vertices.
#include <cstdint>
#include <vector>

#include "asiswalk/env/kd_index.hpp"

namespace asiswalk::env {

struct TreadBoundaryOptions {
  int neighbours = 24;                  // k of the search around each hull vertex; [1, 1024]
  float max_neighbour_distance = 0.08f; // m, farther neighbours are not added; (0, 1]
  float max_height_offset = 0.04f;      // m, added points lie within this of the tread
                                        // height (no points of the next tread); (0, 1]
  float rdp_tolerance = 0.005f;         // m, RDP tolerance; [0, 1]
  int iterations = 1;                   // rounds of steps 1-3 (the paper: 1); [1, 10]
  float edge_sample_spacing = 0.03f;    // m: also search from points this far apart along
                                        // each hull edge, not only from its vertices, so a
                                        // long straight nosing is found along its whole
                                        // length; 0 = vertices only (the paper's literal
                                        // step 2); [0, 1]
};

struct TreadBoundary {
  std::vector<float> polygon;          // K x 3, closed (last != first), counter-clockwise
                                       // in plan, z = the tread's height
  std::vector<std::int32_t> points;    // W_{m,n} after the additions, indices into Q, sorted
  float height = 0;                    // m, median z of the tread's own points
  std::size_t added = 0;               // points added by step 2
};

// Indices of the convex hull (plan x, y) of rows `idx` of the (N,3) array `xyz`,
// counter-clockwise, starting from the lowest-x (then lowest-y) point; collinear
// points dropped (Andrew's monotone chain).
std::vector<std::int32_t> convex_hull_xy(const float* xyz, const std::vector<std::int32_t>& idx);

// RDP on a closed polygon of K x 2 (stride floats per vertex) points; returns kept vertex
// indices in order. The two vertices farthest apart are always kept.
std::vector<std::int32_t> simplify_closed_polygon(const std::vector<float>& xy, std::size_t stride,
                                                  float tolerance);

// B_{m,n} for the tread whose walk-surface points are `tread_points` (indices into Q);
// `index` is a 3-D kd-tree over Q. Throws ParameterError on bad options or indices.
TreadBoundary tread_boundary(const float* q, std::size_t count, const KdIndex<3>& index,
                             const std::vector<std::int32_t>& tread_points,
                             const TreadBoundaryOptions& options = {});

void validate(const TreadBoundaryOptions& options);

}  // namespace asiswalk::env
