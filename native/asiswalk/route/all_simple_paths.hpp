#pragma once
// Method §4.2: the set V^W of all simple walking paths from v_s to v_g, found by
// repeated depth-first search over the (allowed) navigation graph, and the choice
// P = argmin_i c_i·B of Eq. 1 (see path_cost.hpp for c_i). Enumeration is
// exponential in the number of cycles, so it stops at a path count or a time limit;
// the result says whether it did (then V^W, and the choice, may be incomplete).
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"
#include "asiswalk/progress.hpp"
#include "asiswalk/route/constraints.hpp"
#include "asiswalk/route/path_cost.hpp"

namespace asiswalk::route {

struct AllPathsOptions {
  PathPreference preference;
  std::int64_t max_paths = 100000;  // >= 1: stop after this many paths
  double time_limit_s = 1.0;        // seconds, > 0: stop after this long (then not deterministic)
  std::int32_t keep = 4;            // >= 1: how many of the best paths to return, ranked
};

struct PathsResult {
  std::vector<RankedPath> paths;    // best first (by W, ties by node sequence); empty: unreachable
  std::int64_t path_count = 0;      // |V^W| enumerated (DFS), or paths.size() (A*/Yen)
  bool bound_hit = false;           // DFS stopped early (count_bound_hit or time_bound_hit)
  bool count_bound_hit = false;
  bool time_bound_hit = false;
  double normaliser_m = 0;          // L_ref of the cost vectors
  double elapsed_s = 0;
};

// allowed: masks from apply_constraints. start, goal: node ids.
PathsResult all_simple_paths(const env::NavGraph& graph, const AllowedGraph& allowed,
                             std::int32_t start, std::int32_t goal, const AllPathsOptions& options,
                             Progress* progress = nullptr);

}  // namespace asiswalk::route
