// Path choice (method §4.2, Eq. 1), A*/Yen against the DFS, and the constraints.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <set>

#include "asiswalk/error.hpp"
#include "asiswalk/route/all_simple_paths.hpp"
#include "asiswalk/route/best_paths.hpp"
#include "asiswalk/route/constraints.hpp"
#include "graph_builder.hpp"

using namespace asiswalk;
using namespace asiswalk::route;
using asiswalk::test::GraphBuilder;

namespace {

AllowedGraph everything(const env::NavGraph& g) { return apply_constraints(g, RouteConstraints{}); }

// Two routes from A (0,0) to B (10,0): a short narrow one straight along y = 0
// (radius 0.4 m: 0.8 m clear width) and a long wide one via (5, 4) (radius 1.6 m).
struct TwoRoutes {
  env::NavGraph graph;
  std::int32_t a, b;
  std::vector<std::int32_t> narrow_chain;
};
TwoRoutes two_routes() {
  GraphBuilder gb;
  TwoRoutes t;
  t.a = gb.node(0, 0, 0, 1.6f);
  t.b = gb.node(10, 0, 0, 1.6f);
  const std::int32_t top = gb.node(5, 4, 0, 1.6f);
  t.narrow_chain = gb.chain(t.a, t.b, 0.5f, 0.4f);
  gb.chain(t.a, top, 0.5f, 1.6f);
  gb.chain(top, t.b, 0.5f, 1.6f);
  t.graph = gb.build();
  return t;
}

bool contains(const std::vector<std::int32_t>& v, std::int32_t x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

TEST_CASE("simple path counts of grids match the known numbers (3x3: 12, 4x4: 184)") {
  for (auto [n, expected] : {std::pair{3, 12}, std::pair{4, 184}, std::pair{5, 8512}}) {
    GraphBuilder b;
    const auto ids = test::add_grid(b, n, n, 1.0f, 0, 1.0f);
    const auto g = b.build();
    const auto r = all_simple_paths(g, everything(g), ids.front(), ids.back(), AllPathsOptions{});
    CHECK(r.path_count == expected);
    CHECK_FALSE(r.bound_hit);
    CHECK(r.paths.front().cost.length_m == doctest::Approx(2.0 * (n - 1)));
    CHECK(r.paths.front().nodes.size() == static_cast<std::size_t>(2 * n - 1));
  }
}

TEST_CASE("the DFS reports its count bound") {
  GraphBuilder b;
  const auto ids = test::add_grid(b, 5, 5, 1.0f, 0, 1.0f);
  const auto g = b.build();
  AllPathsOptions o;
  o.max_paths = 100;
  const auto r = all_simple_paths(g, everything(g), ids.front(), ids.back(), o);
  CHECK(r.path_count == 100);
  CHECK(r.bound_hit);
  CHECK(r.count_bound_hit);
  CHECK_FALSE(r.time_bound_hit);
}

TEST_CASE("beta flips the choice between a short narrow route and a long wide one") {
  const auto t = two_routes();
  const auto allowed = everything(t.graph);
  AllPathsOptions o;
  o.preference.beta_distance = 1;
  o.preference.beta_narrowness = 0;
  auto r = all_simple_paths(t.graph, allowed, t.a, t.b, o);
  REQUIRE(r.path_count == 2);
  CHECK(contains(r.paths[0].nodes, t.narrow_chain[3]));
  CHECK(r.paths[0].cost.length_m == doctest::Approx(10.0));
  // Cost vectors share the normaliser max L = 2 * sqrt(41).
  CHECK(r.normaliser_m == doctest::Approx(2 * std::sqrt(41.0)).epsilon(1e-4));
  CHECK(r.paths[0].cost_vector[0] == doctest::Approx(10 / (2 * std::sqrt(41.0))).epsilon(1e-4));
  // n(0.4 m) = (1.5 - 0.4) / 1.2 = 0.9167 on the narrow route; the ends (1.6 m) are open.
  CHECK(r.paths[0].cost.narrow_length_m == doctest::Approx(10.0 * 1.1 / 1.2 - 0.5 * 1.1 / 1.2).epsilon(1e-3));
  CHECK(r.paths[1].cost.narrow_length_m == doctest::Approx(0.0));

  o.preference.beta_distance = 0.3f;
  o.preference.beta_narrowness = 1;
  r = all_simple_paths(t.graph, allowed, t.a, t.b, o);
  CHECK_FALSE(contains(r.paths[0].nodes, t.narrow_chain[3]));
  CHECK(r.paths[0].cost.length_m == doctest::Approx(2 * std::sqrt(41.0)).epsilon(1e-4));

  BestPathsOptions bo;
  bo.preference = o.preference;
  bo.k = 2;
  const auto a = best_paths(t.graph, allowed, t.a, t.b, bo);
  REQUIRE(a.paths.size() == 2);
  CHECK(a.paths[0].nodes == r.paths[0].nodes);
  CHECK(a.paths[1].nodes == r.paths[1].nodes);
}

TEST_CASE("minimum clear width excludes the narrow route") {
  const auto t = two_routes();
  RouteConstraints c;
  c.min_clear_width_m = 0.9f;  // the narrow route is 0.8 m wide
  const auto allowed = apply_constraints(t.graph, c);
  const auto r = all_simple_paths(t.graph, allowed, t.a, t.b, AllPathsOptions{});
  REQUIRE(r.path_count == 1);
  CHECK_FALSE(contains(r.paths[0].nodes, t.narrow_chain[3]));
}

TEST_CASE("stairs versus ramp: by preference, by step_free, by max step height and slope") {
  // Floor A at z = 0 and floor B at z = 1.02: stairs of 6 risers of 0.17 m straight ahead
  // (short), or a 1:12 ramp (4.76 deg) round the side (long).
  GraphBuilder gb;
  const std::int32_t a = gb.node(0, 0, 0, 0.8f);
  const std::int32_t b = gb.node(4.0f, 0, 1.02f, 0.8f);
  std::int32_t prev = a;
  std::vector<std::int32_t> treads;
  for (int k = 1; k <= 6; ++k) {  // treads 0.5 m deep at x = 0.5 .. 3.0
    const std::int32_t id = gb.node(0.5f * k, 0, 0.17f * k, 0.6f, env::NodeKind::StairTread, 0.0f);
    gb.edge(prev, id);
    prev = id;
    treads.push_back(id);
  }
  gb.edge(prev, b);  // landing on B: rise 0 (tread 6 at 1.02)
  // Ramp: A -> (0, 4, 0) floor, ramp up to (12.24, 4, 1.02) (run 12.24 m), then floor to B.
  const std::int32_t r0 = gb.node(0, 4, 0, 0.8f);
  const std::int32_t r1 = gb.node(12.24f, 4, 1.02f, 0.8f, env::NodeKind::Ramp, 4.76f);
  gb.chain(a, r0, 0.5f, 0.8f);
  const auto ramp = gb.chain(r0, r1, 0.5f, 0.8f, env::NodeKind::Ramp, 4.76f);
  gb.chain(r1, b, 0.5f, 0.8f);
  const auto g = gb.build();

  auto best = [&](const RouteConstraints& c) {
    const auto r = all_simple_paths(g, apply_constraints(g, c), a, b, AllPathsOptions{});
    return r.paths.empty() ? std::vector<std::int32_t>{} : r.paths[0].nodes;
  };
  CHECK(contains(best(RouteConstraints{}), treads[2]));  // shortest: stairs
  RouteConstraints c;
  c.step_free = true;
  auto p = best(c);
  CHECK_FALSE(contains(p, treads[2]));
  CHECK(contains(p, ramp[5]));
  c = RouteConstraints{};
  c.max_step_height_m = 0.15f;  // risers are 0.17 m
  CHECK(contains(best(c), ramp[5]));
  c = RouteConstraints{};
  c.max_slope_deg = 4.0f;  // the ramp is steeper: stairs remain
  CHECK(contains(best(c), treads[2]));
  c.step_free = true;  // and nothing remains
  CHECK(best(c).empty());
  // On the ramp consecutive nodes rise ~0.04 m without a step: the slope explains it.
  const std::int32_t j = find_edge(g, ramp[3], ramp[4]);
  CHECK(g.edge_rise[j] > 0.03f);
  CHECK(unexplained_rise(g, ramp[3], j) == doctest::Approx(0.0f).epsilon(1e-3));
  CHECK(unexplained_rise(g, treads[0], find_edge(g, treads[0], treads[1])) == doctest::Approx(0.17f).epsilon(1e-3));
}

TEST_CASE("A* and Yen agree with the DFS on random graphs wherever the DFS completes") {
  std::mt19937 rng(20161);
  std::uniform_real_distribution<float> coord(0, 10), radius(0.2f, 2.0f), beta(0, 1);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    GraphBuilder gb;
    const int n = 12 + trial % 10;
    for (int i = 0; i < n; ++i) gb.node(coord(rng), coord(rng), 0.1f * coord(rng), radius(rng));
    const auto probe = gb.build();
    // Connect each node to its 3 nearest (random geometric graph), edges kept once.
    std::set<std::pair<int, int>> added;
    for (int i = 0; i < n; ++i) {
      std::vector<std::pair<float, int>> d;
      for (int k = 0; k < n; ++k)
        if (k != i) {
          const float* p = &probe.node_position[3 * i];
          const float* q = &probe.node_position[3 * k];
          d.emplace_back(std::hypot(p[0] - q[0], p[1] - q[1]), k);
        }
      std::sort(d.begin(), d.end());
      for (int m = 0; m < 3; ++m) {
        const auto key = std::minmax(i, d[m].second);
        if (added.insert(key).second) gb.edge(key.first, key.second);
      }
    }
    const auto g = gb.build();
    RouteConstraints c;
    c.max_step_height_m = 100;
    const auto allowed = apply_constraints(g, c);
    PathPreference pref;
    pref.beta_distance = beta(rng);
    pref.beta_narrowness = beta(rng);
    const std::int32_t s = 0, t = n - 1;
    AllPathsOptions dfs;
    dfs.preference = pref;
    dfs.keep = 5;
    dfs.time_limit_s = 10;
    const auto all = all_simple_paths(g, allowed, s, t, dfs);
    if (all.bound_hit || all.paths.empty()) continue;
    BestPathsOptions bo;
    bo.preference = pref;
    bo.k = 5;
    const auto best = best_paths(g, allowed, s, t, bo);
    REQUIRE(best.paths.size() == all.paths.size());
    CHECK(best.paths[0].nodes == all.paths[0].nodes);
    for (std::size_t i = 0; i < all.paths.size(); ++i)
      CHECK(best.paths[i].weighted == doctest::Approx(all.paths[i].weighted).epsilon(1e-9));
    // Recomputing the cost from the node sequence gives the same L and N.
    const auto& p = all.paths[0];
    const auto cost = path_cost(g, p.nodes.data(), p.nodes.size(), pref);
    CHECK(cost.length_m == doctest::Approx(p.cost.length_m).epsilon(1e-6));
    CHECK(cost.narrow_length_m == doctest::Approx(p.cost.narrow_length_m).epsilon(1e-6));
    ++compared;
  }
  CHECK(compared >= 30);
}

TEST_CASE("unreachable goals give empty results, bad inputs ParameterError") {
  GraphBuilder gb;
  const auto left = test::add_grid(gb, 3, 3, 1.0f, 0, 1.0f);
  const auto right = test::add_grid(gb, 2, 2, 1.0f, 0, 1.0f, 10, 0);
  const auto g = gb.build();
  const auto allowed = everything(g);
  CHECK(all_simple_paths(g, allowed, left[0], right[0], AllPathsOptions{}).paths.empty());
  CHECK(best_paths(g, allowed, left[0], right[0], BestPathsOptions{}).paths.empty());
  CHECK_THROWS_AS(all_simple_paths(g, allowed, -1, right[0], AllPathsOptions{}), ParameterError);
  AllPathsOptions bad;
  bad.preference.beta_distance = 1.5f;
  CHECK_THROWS_AS(all_simple_paths(g, allowed, left[0], left[1], bad), ParameterError);
  env::NavGraph broken = g;
  broken.indices[0] = 99;
  CHECK_THROWS_AS(check_nav_graph(broken), ParameterError);
  broken = g;
  broken.edge_rise.pop_back();
  CHECK_THROWS_AS(check_nav_graph(broken), ParameterError);
}
