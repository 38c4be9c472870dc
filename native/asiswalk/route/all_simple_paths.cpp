#include "asiswalk/route/all_simple_paths.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "asiswalk/error.hpp"
#include "asiswalk/route/junction_graph.hpp"

namespace asiswalk::route {

namespace {

struct Kept {
  double weight, length, narrow;
  std::vector<std::int32_t> edges;
  bool operator<(const Kept& o) const {
    if (weight != o.weight) return weight < o.weight;
    return edges < o.edges;
  }
};

}  // namespace

void check_ends(const env::NavGraph& g, std::int32_t s, std::int32_t t) {
  const std::int32_t v = static_cast<std::int32_t>(g.node_count());
  if (s < 0 || s >= v) throw ParameterError("start", "node " + std::to_string(s) + " is not in the graph");
  if (t < 0 || t >= v) throw ParameterError("goal", "node " + std::to_string(t) + " is not in the graph");
}

PathsResult all_simple_paths(const env::NavGraph& g, const AllowedGraph& a, std::int32_t s,
                             std::int32_t t, const AllPathsOptions& opt, Progress* progress) {
  using clock = std::chrono::steady_clock;
  const auto began = clock::now();
  check_preference(opt.preference);
  if (opt.max_paths < 1) throw ParameterError("max_paths", "must be >= 1");
  if (!(opt.time_limit_s > 0)) throw ParameterError("time_limit_s", "must be > 0 s");
  if (opt.keep < 1) throw ParameterError("keep", "must be >= 1");
  check_ends(g, s, t);
  PathsResult r;
  auto finish = [&]() {
    r.elapsed_s = std::chrono::duration<double>(clock::now() - began).count();
    r.bound_hit = r.count_bound_hit || r.time_bound_hit;
    return r;
  };
  if (!a.node_ok[s] || !a.node_ok[t]) return finish();
  if (s == t) {
    r.paths.push_back(RankedPath{{s}, {}, 0, {0, 0}});
    r.path_count = 1;
    return finish();
  }
  const detail::JunctionGraph jg = detail::build_junction_graph(g, a, s, t, opt.preference);
  const std::int32_t J = static_cast<std::int32_t>(jg.junction_node.size());
  // Out-edges of each junction tried nearest-to-goal first (the set of paths is the same;
  // a bounded search then finds good paths early). Ties by edge id: deterministic.
  std::vector<std::int32_t> order(jg.to.size());
  {
    const float* goal = &g.node_position[3 * t];
    std::vector<double> d(J);
    for (std::int32_t j = 0; j < J; ++j) {
      const float* p = &g.node_position[3 * jg.junction_node[j]];
      d[j] = std::hypot(p[0] - goal[0], p[1] - goal[1], p[2] - goal[2]);
    }
    for (std::size_t e = 0; e < order.size(); ++e) order[e] = static_cast<std::int32_t>(e);
    for (std::int32_t j = 0; j < J; ++j)
      std::sort(order.begin() + jg.indptr[j], order.begin() + jg.indptr[j + 1],
                [&](std::int32_t a, std::int32_t b) {
                  const double da = d[jg.to[a]] + jg.length[a], db = d[jg.to[b]] + jg.length[b];
                  return da != db ? da < db : a < b;
                });
  }
  std::vector<std::uint8_t> on_path(J, 0);
  struct Frame { std::int32_t node, cursor; };
  std::vector<Frame> frames{{jg.source, jg.indptr[jg.source]}};
  std::vector<std::int32_t> edges;
  std::vector<double> pw{0}, pl{0}, pn{0};  // prefix weight, length, narrow length per frame
  on_path[jg.source] = 1;
  std::vector<Kept> kept;
  double max_length = 0;
  std::uint64_t steps = 0;
  const auto deadline = began + std::chrono::duration_cast<clock::duration>(
                                    std::chrono::duration<double>(opt.time_limit_s));
  while (!frames.empty()) {
    Frame& f = frames.back();
    if (f.cursor == jg.indptr[f.node + 1]) {
      on_path[f.node] = 0;
      frames.pop_back();
      if (!edges.empty()) {
        edges.pop_back();
        pw.pop_back(); pl.pop_back(); pn.pop_back();
      }
      continue;
    }
    const std::int32_t e = order[f.cursor++];
    const std::int32_t w = jg.to[e];
    if (on_path[w]) continue;
    if ((++steps & 4095) == 0) {
      if (clock::now() > deadline) { r.time_bound_hit = true; break; }
      if ((steps & 0xFFFFF) == 0)
        report(progress, static_cast<double>(r.path_count) / static_cast<double>(opt.max_paths), "paths");
    }
    const double weight = pw.back() + jg.weight[e];
    const double length = pl.back() + jg.length[e];
    const double narrow = pn.back() + jg.narrow[e];
    if (w == jg.target) {
      ++r.path_count;
      max_length = std::max(max_length, length);
      const bool fits = static_cast<std::int32_t>(kept.size()) < opt.keep;
      if (fits || weight <= kept.back().weight) {
        Kept k{weight, length, narrow, edges};
        k.edges.push_back(e);
        if (fits || k < kept.back()) {
          if (!fits) kept.pop_back();
          kept.insert(std::upper_bound(kept.begin(), kept.end(), k), std::move(k));
        }
      }
      if (r.path_count >= opt.max_paths) { r.count_bound_hit = true; break; }
      continue;
    }
    on_path[w] = 1;
    frames.push_back({w, jg.indptr[w]});
    edges.push_back(e);
    pw.push_back(weight); pl.push_back(length); pn.push_back(narrow);
  }
  for (const Kept& k : kept)
    r.paths.push_back(RankedPath{detail::expand_path(jg, k.edges), {k.length, k.narrow}, k.weight, {0, 0}});
  r.normaliser_m = max_length;
  normalise_cost_vectors(r.paths, max_length);
  return finish();
}

}  // namespace asiswalk::route
