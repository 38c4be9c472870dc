#include "asiswalk/route/best_paths.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <set>
#include <string>

#include "asiswalk/error.hpp"
#include "asiswalk/route/junction_graph.hpp"

namespace asiswalk::route {

void check_ends(const env::NavGraph& g, std::int32_t s, std::int32_t t);  // all_simple_paths.cpp

namespace {

struct Found {
  double weight = 0, length = 0, narrow = 0;
  std::vector<std::int32_t> edges;
  bool operator<(const Found& o) const {
    if (weight != o.weight) return weight < o.weight;
    return edges < o.edges;
  }
};

class AStar {
 public:
  explicit AStar(const detail::JunctionGraph& jg, const env::NavGraph& g) : jg_(jg) {
    const std::size_t J = jg.junction_node.size();
    h_.resize(J);
    const float* goal = &g.node_position[3 * jg.junction_node[jg.target]];
    for (std::size_t j = 0; j < J; ++j) {
      const float* p = &g.node_position[3 * jg.junction_node[j]];
      const double dx = p[0] - goal[0], dy = p[1] - goal[1], dz = p[2] - goal[2];
      h_[j] = jg.heuristic_scale * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    dist_.assign(J, inf());
    via_.assign(J, -1);
    closed_.assign(J, 0);
  }

  // Least-weight path from `from` to the target avoiding banned nodes/edges; false if none.
  bool run(std::int32_t from, const std::vector<std::uint8_t>& banned_node,
           const std::vector<std::uint8_t>& banned_edge, std::vector<std::int32_t>& edges_out) {
    for (std::int32_t j : touched_) { dist_[j] = inf(); via_[j] = -1; closed_[j] = 0; }
    touched_.clear();
    using Item = std::pair<double, std::int32_t>;  // (f, node); ties by node id
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist_[from] = 0;
    touched_.push_back(from);
    open.push({h_[from], from});
    while (!open.empty()) {
      const std::int32_t u = open.top().second;
      open.pop();
      if (closed_[u]) continue;
      closed_[u] = 1;
      if (u == jg_.target) {
        edges_out.clear();
        for (std::int32_t x = u; x != from;) {
          const std::int32_t e = via_[x];
          edges_out.push_back(e);
          x = edge_source(e);
        }
        std::reverse(edges_out.begin(), edges_out.end());
        return true;
      }
      for (std::int32_t e = jg_.indptr[u]; e < jg_.indptr[u + 1]; ++e) {
        const std::int32_t w = jg_.to[e];
        if (closed_[w] || banned_node[w] || banned_edge[e]) continue;
        const double d = dist_[u] + jg_.weight[e];
        if (d < dist_[w]) {
          if (dist_[w] == inf()) touched_.push_back(w);
          dist_[w] = d;
          via_[w] = e;
          open.push({d + h_[w], w});
        }
      }
    }
    return false;
  }

  std::int32_t edge_source(std::int32_t e) const {
    // CSR: the source is the row containing e.
    auto it = std::upper_bound(jg_.indptr.begin(), jg_.indptr.end(), e);
    return static_cast<std::int32_t>(it - jg_.indptr.begin()) - 1;
  }

 private:
  static double inf() { return std::numeric_limits<double>::infinity(); }
  const detail::JunctionGraph& jg_;
  std::vector<double> h_, dist_;
  std::vector<std::int32_t> via_, touched_;
  std::vector<std::uint8_t> closed_;
};

Found totals(const detail::JunctionGraph& jg, std::vector<std::int32_t> edges) {
  Found f;
  for (std::int32_t e : edges) {
    f.weight += jg.weight[e];
    f.length += jg.length[e];
    f.narrow += jg.narrow[e];
  }
  f.edges = std::move(edges);
  return f;
}

}  // namespace

PathsResult best_paths(const env::NavGraph& g, const AllowedGraph& a, std::int32_t s, std::int32_t t,
                       const BestPathsOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto began = clock::now();
  check_preference(opt.preference);
  if (opt.k < 1 || opt.k > 100) throw ParameterError("k_alternatives", "k must be in [1, 100]");
  check_ends(g, s, t);
  PathsResult r;
  auto finish = [&]() {
    r.path_count = static_cast<std::int64_t>(r.paths.size());
    r.elapsed_s = std::chrono::duration<double>(clock::now() - began).count();
    return r;
  };
  if (!a.node_ok[s] || !a.node_ok[t]) return finish();
  if (s == t) {
    r.paths.push_back(RankedPath{{s}, {}, 0, {0, 0}});
    return finish();
  }
  const detail::JunctionGraph jg = detail::build_junction_graph(g, a, s, t, opt.preference);
  const std::size_t J = jg.junction_node.size();
  AStar astar(jg, g);
  std::vector<std::uint8_t> banned_node(J, 0), banned_edge(jg.to.size(), 0);
  std::vector<std::int32_t> edges;
  if (!astar.run(jg.source, banned_node, banned_edge, edges)) return finish();

  // Yen: A = accepted paths (ranked), B = candidates.
  std::vector<Found> accepted{totals(jg, edges)};
  std::set<Found> candidates;
  std::set<std::vector<std::int32_t>> seen{edges};
  while (static_cast<std::int32_t>(accepted.size()) < opt.k) {
    const Found last = accepted.back();
    std::int32_t spur = jg.source;
    for (std::size_t i = 0; i < last.edges.size(); ++i) {
      // Root = last.edges[0..i), ending at `spur`.
      for (const Found& p : accepted)
        if (p.edges.size() > i && std::equal(last.edges.begin(), last.edges.begin() + i, p.edges.begin()))
          banned_edge[p.edges[i]] = 1;
      if (astar.run(spur, banned_node, banned_edge, edges)) {
        std::vector<std::int32_t> full(last.edges.begin(), last.edges.begin() + i);
        full.insert(full.end(), edges.begin(), edges.end());
        if (seen.insert(full).second) candidates.insert(totals(jg, std::move(full)));
      }
      for (const Found& p : accepted)
        if (p.edges.size() > i) banned_edge[p.edges[i]] = 0;
      banned_node[spur] = 1;
      spur = jg.to[last.edges[i]];
    }
    std::fill(banned_node.begin(), banned_node.end(), 0);
    if (candidates.empty()) break;
    accepted.push_back(*candidates.begin());
    candidates.erase(candidates.begin());
  }
  double max_length = 0;
  for (const Found& f : accepted) {
    r.paths.push_back(RankedPath{detail::expand_path(jg, f.edges), {f.length, f.narrow}, f.weight, {0, 0}});
    max_length = std::max(max_length, f.length);
  }
  r.normaliser_m = max_length;
  normalise_cost_vectors(r.paths, max_length);
  return finish();
}

}  // namespace asiswalk::route
