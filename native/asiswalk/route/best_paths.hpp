#pragma once
// The best path under Eq. 1 without enumerating V^W (the paper's future work): A* over
// the additive weight W = sum l_e (β1 + β2 n_e + 1e-6) (path_cost.hpp), heuristic
// β1 * |t(v) - t(v_g)| (admissible: an edge is never shorter than the straight line),
// then the k best simple paths ranked by Yen's algorithm.
#include <cstdint>

#include "asiswalk/env/nav_graph.hpp"
#include "asiswalk/route/all_simple_paths.hpp"
#include "asiswalk/route/constraints.hpp"
#include "asiswalk/route/path_cost.hpp"

namespace asiswalk::route {

struct BestPathsOptions {
  PathPreference preference;
  std::int32_t k = 1;  // [1, 100]: number of ranked paths (the best and k-1 alternatives)
};

// Same result type as the DFS; path_count = paths.size(), bound_hit = false.
PathsResult best_paths(const env::NavGraph& graph, const AllowedGraph& allowed, std::int32_t start,
                       std::int32_t goal, const BestPathsOptions& options);

}  // namespace asiswalk::route
