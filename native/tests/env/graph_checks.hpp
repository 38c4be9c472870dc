#pragma once
// Graph queries shared by the env/ tests.
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::test {

// Connected component id of every node (BFS in node order).
inline std::vector<int> components(const env::NavGraph& g, int* count = nullptr) {
  const int V = int(g.node_count());
  std::vector<int> comp(V, -1);
  int n = 0;
  for (int s = 0; s < V; ++s) {
    if (comp[s] >= 0) continue;
    std::vector<int> stack{s};
    comp[s] = n;
    while (!stack.empty()) {
      int v = stack.back();
      stack.pop_back();
      for (int e = g.indptr[v]; e < g.indptr[v + 1]; ++e)
        if (comp[g.indices[e]] < 0) {
          comp[g.indices[e]] = n;
          stack.push_back(g.indices[e]);
        }
    }
    ++n;
  }
  if (count) *count = n;
  return comp;
}

// The node nearest to (x, y, z).
inline int nearest_node(const env::NavGraph& g, float x, float y, float z) {
  int best = -1;
  float bd = 1e30f;
  for (std::size_t v = 0; v < g.node_count(); ++v) {
    float dx = g.node_position[3 * v] - x, dy = g.node_position[3 * v + 1] - y,
          dz = g.node_position[3 * v + 2] - z;
    float d = dx * dx + dy * dy + dz * dz;
    if (d < bd) { bd = d; best = int(v); }
  }
  return best;
}

}  // namespace asiswalk::test
