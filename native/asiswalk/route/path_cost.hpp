#pragma once
// The path cost of method §4.2, Eq. 1: P = argmin_i (c_i · B), c_i = [d_i, b_i],
// B = [β1, β2], β_k in [0, 1].
//
// Our reading, made additive so that A* minimises exactly what Eq. 1 ranks:
//   narrowness of a node    n(v) = clamp((r_open - r(v)) / (r_open - r_tight), 0, 1)
//                                  (0 in open space, 1 where the clearance radius r(v)
//                                  is at or below r_tight)
//   narrowness of an edge   n_e  = (n(v_i) + n(v_j)) / 2
//   path length             L_i  = sum_e l_e                      (metres)
//   narrow length           N_i  = sum_e l_e n_e   (metres walked "in narrowness", <= L_i)
//   cost vector             c_i  = [L_i, N_i] / L_ref, L_ref = max_j L_j over the paths
//                                  compared (all of V^W for the depth-first search, the
//                                  ranked set for A*/Yen), so d_i, b_i are in [0, 1].
// Both components share one positive normaliser, so argmin_i c_i·B is the path of least
// additive weight  W_i = β1 L_i + β2 N_i + 1e-6 L_i  = sum over edges of
// l_e (β1 + β2 n_e + 1e-6); the 1e-6 share of length breaks ties toward the shorter
// path (and makes B = [0, 0] mean "shortest"). A* and the DFS rank by W_i.
#include <array>
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::route {

struct PathPreference {
  float beta_distance = 1.0f;      // β1, [0, 1]: weight of the travel distance
  float beta_narrowness = 0.0f;    // β2, [0, 1]: weight of the narrowness
  float open_radius_m = 1.5f;      // metres, > tight_radius_m: radius at which n(v) = 0
  float tight_radius_m = 0.3f;     // metres, >= 0: radius at or below which n(v) = 1
};

// Throws ParameterError for a β outside [0, 1] or radii out of order.
void check_preference(const PathPreference& preference);

float node_narrowness(float radius, const PathPreference& preference);

struct PathCost {
  double length_m = 0;         // L_i
  double narrow_length_m = 0;  // N_i
};

double weighted_cost(const PathCost& cost, const PathPreference& preference);

// One path V^i of V^W: node ids from v_s to v_g, its costs and its cost vector c_i.
struct RankedPath {
  std::vector<std::int32_t> nodes;
  PathCost cost;
  double weighted = 0;                    // W_i
  std::array<float, 2> cost_vector{0, 0}; // c_i = [d_i, b_i]
};

// Costs of a node sequence along the graph's edges; ParameterError("path", ...) when two
// consecutive nodes are not adjacent.
PathCost path_cost(const env::NavGraph& graph, const std::int32_t* nodes, std::size_t count,
                   const PathPreference& preference);

// Fills cost_vector = [L, N] / normaliser_m (zeros when normaliser_m <= 0).
void normalise_cost_vectors(std::vector<RankedPath>& paths, double normaliser_m);

// The directed edge entry from a to b, or -1.
std::int32_t find_edge(const env::NavGraph& graph, std::int32_t a, std::int32_t b);

}  // namespace asiswalk::route
