#pragma once
// Internal to route/: the allowed navigation graph reduced for searching from v_s to
// v_g. Nodes that cannot lie on a simple v_s-v_g path through a dead end are peeled
// off (repeatedly removing degree-1 nodes other than v_s, v_g), and every chain of
// degree-2 nodes becomes one edge carrying its summed length L, narrow length N and
// weight W. Simple paths of this graph and of the allowed graph correspond one to
// one, with the same L, N, W, so the DFS and A* run on it unchanged — only faster
// (a medial-axis graph is mostly chains).
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"
#include "asiswalk/route/constraints.hpp"
#include "asiswalk/route/path_cost.hpp"

namespace asiswalk::route::detail {

struct JunctionGraph {
  std::vector<std::int32_t> junction_node;  // J: original node of each junction
  std::vector<std::int32_t> node_junction;  // V: junction id or -1
  std::vector<std::int32_t> indptr;         // J+1, CSR over junctions
  std::vector<std::int32_t> to;             // E_J: target junction
  std::vector<double> length, narrow, weight;
  std::vector<std::int32_t> chain_begin;    // E_J+1: interior nodes chain_nodes[b..e)
  std::vector<std::int32_t> chain_nodes;
  std::int32_t source = -1, target = -1;    // junction ids of v_s and v_g
  double heuristic_scale = 0;               // A*: h(j) = scale * |t(j) - t(v_g)|
};

JunctionGraph build_junction_graph(const env::NavGraph& graph, const AllowedGraph& allowed,
                                   std::int32_t start, std::int32_t goal,
                                   const PathPreference& preference);

// Original node sequence of a path given as junction edge ids from `source`.
std::vector<std::int32_t> expand_path(const JunctionGraph& jg, const std::vector<std::int32_t>& edges);

}  // namespace asiswalk::route::detail
