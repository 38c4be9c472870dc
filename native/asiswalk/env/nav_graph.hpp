#pragma once
// The navigation graph G_N = (V, E, c, t) of method §3.3, as flat arrays
// (CSR adjacency) so that it crosses to Python without copies.
//   V nodes, each on a medial pixel of a walk-surface image I_k:
//     t(v)  node_position      V x 3, metres, on the walk surface (not pelvis height)
//     r(v)  node_radius        V, metres: clearance to the nearest wall/obstacle point at
//                              body height (not merely to the edge of the scanned floor)
//     h_v   node_step_height   V, metres: walkable step height of the node's cylinder c(v)
//           node_surface       V, index k of the walk surface W_k the node lies on
//           node_kind          V, what the surface is: NodeKind below
//           node_slope_deg     V, degrees, running slope of the surface's fitted plane
//   E edges, undirected, stored both ways in CSR: neighbours of v are
//     indices[indptr[v] .. indptr[v+1]); each directed entry j also has
//     edge_region_centroid  E2 x 3, centroid I(v_i, v_j) of the common region of the two
//                           cylinders (method §4.2 builds the trajectory through it)
//     edge_length           E2, metres, |t(v_i) - t(v_j)|
//     edge_rise             E2, metres, z(v_j) - z(v_i) (signed: up is positive)
#include <cstdint>
#include <vector>

namespace asiswalk::env {

enum class NodeKind : std::int32_t { Floor = 0, Ramp = 1, StairTread = 2 };

struct NavGraph {
  std::vector<float> node_position;         // V*3
  std::vector<float> node_radius;           // V
  std::vector<float> node_step_height;      // V
  std::vector<std::int32_t> node_surface;   // V
  std::vector<std::int32_t> node_kind;      // V, NodeKind values
  std::vector<float> node_slope_deg;        // V
  std::vector<std::int32_t> indptr;         // V+1
  std::vector<std::int32_t> indices;        // E2
  std::vector<float> edge_region_centroid;  // E2*3
  std::vector<float> edge_length;           // E2
  std::vector<float> edge_rise;             // E2

  std::size_t node_count() const { return node_radius.size(); }
  std::size_t directed_edge_count() const { return indices.size(); }
};

}  // namespace asiswalk::env
