#include "asiswalk/route/junction_graph.hpp"

#include <algorithm>
#include <cmath>

namespace asiswalk::route::detail {

JunctionGraph build_junction_graph(const env::NavGraph& g, const AllowedGraph& a,
                                   std::int32_t s, std::int32_t t, const PathPreference& p) {
  const std::int32_t v = static_cast<std::int32_t>(g.node_count());
  std::vector<float> narrow(v);
  for (std::int32_t i = 0; i < v; ++i) narrow[i] = node_narrowness(g.node_radius[i], p);

  // Usable directed entries: allowed and leading to a different node.
  auto usable = [&](std::int32_t j) { return a.edge_ok[j] != 0; };
  std::vector<std::int32_t> degree(v, 0);
  std::vector<std::uint8_t> alive(v, 0);
  for (std::int32_t i = 0; i < v; ++i) {
    if (!a.node_ok[i]) continue;
    alive[i] = 1;
    for (std::int32_t j = g.indptr[i]; j < g.indptr[i + 1]; ++j) degree[i] += usable(j);
  }
  // Peel dead ends (never on a simple s-t path).
  std::vector<std::int32_t> queue;
  for (std::int32_t i = 0; i < v; ++i)
    if (alive[i] && degree[i] <= 1 && i != s && i != t) queue.push_back(i);
  while (!queue.empty()) {
    const std::int32_t x = queue.back();
    queue.pop_back();
    if (!alive[x]) continue;
    alive[x] = 0;
    for (std::int32_t j = g.indptr[x]; j < g.indptr[x + 1]; ++j) {
      if (!usable(j)) continue;
      const std::int32_t y = g.indices[j];
      if (!alive[y]) continue;
      if (--degree[y] <= 1 && y != s && y != t) queue.push_back(y);
    }
  }

  JunctionGraph jg;
  jg.node_junction.assign(v, -1);
  for (std::int32_t i = 0; i < v; ++i) {
    if (!alive[i]) continue;
    if (degree[i] != 2 || i == s || i == t) {
      jg.node_junction[i] = static_cast<std::int32_t>(jg.junction_node.size());
      jg.junction_node.push_back(i);
    }
  }
  jg.source = s >= 0 ? jg.node_junction[s] : -1;
  jg.target = t >= 0 ? jg.node_junction[t] : -1;

  double scale = 1.0;
  jg.indptr.push_back(0);
  jg.chain_begin.push_back(0);
  for (std::int32_t u : jg.junction_node) {
    for (std::int32_t j = g.indptr[u]; j < g.indptr[u + 1]; ++j) {
      if (!usable(j) || !alive[g.indices[j]]) continue;
      std::int32_t prev = u, cur = g.indices[j], entry = j;
      double length = 0, narrow_length = 0;
      const std::size_t chain_start = jg.chain_nodes.size();
      bool ok = true;
      for (std::int32_t steps = 0;; ++steps) {
        const double l = g.edge_length[entry];
        const float* pa = &g.node_position[3 * prev];
        const float* pb = &g.node_position[3 * cur];
        const double dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
        const double euclid = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (euclid > 1e-9) scale = std::min(scale, l / euclid);
        length += l;
        narrow_length += l * 0.5 * (narrow[prev] + narrow[cur]);
        if (jg.node_junction[cur] >= 0) break;
        if (steps > v) { ok = false; break; }
        jg.chain_nodes.push_back(cur);
        std::int32_t next_entry = -1;
        for (std::int32_t k = g.indptr[cur]; k < g.indptr[cur + 1]; ++k) {
          if (!usable(k) || !alive[g.indices[k]] || g.indices[k] == prev) continue;
          next_entry = k;
          break;
        }
        if (next_entry < 0) { ok = false; break; }
        prev = cur;
        cur = g.indices[next_entry];
        entry = next_entry;
      }
      // A chain back to u (a loop) is never part of a simple path.
      if (!ok || cur == u) {
        jg.chain_nodes.resize(chain_start);
        continue;
      }
      jg.to.push_back(jg.node_junction[cur]);
      jg.length.push_back(length);
      jg.narrow.push_back(narrow_length);
      jg.weight.push_back(weighted_cost(PathCost{length, narrow_length}, p));
      jg.chain_begin.push_back(static_cast<std::int32_t>(jg.chain_nodes.size()));
    }
    jg.indptr.push_back(static_cast<std::int32_t>(jg.to.size()));
  }
  jg.heuristic_scale = std::max(0.0, scale) * p.beta_distance * (1.0 - 1e-9);
  return jg;
}

std::vector<std::int32_t> expand_path(const JunctionGraph& jg, const std::vector<std::int32_t>& edges) {
  std::vector<std::int32_t> nodes;
  if (jg.source < 0) return nodes;
  nodes.push_back(jg.junction_node[jg.source]);
  for (std::int32_t e : edges) {
    for (std::int32_t k = jg.chain_begin[e]; k < jg.chain_begin[e + 1]; ++k)
      nodes.push_back(jg.chain_nodes[k]);
    nodes.push_back(jg.junction_node[jg.to[e]]);
  }
  return nodes;
}

}  // namespace asiswalk::route::detail
