// Routes (issue 5): DFS over V^W and A* (+ Yen) on navigation graphs of growing size up to
// a multi-floor building of >= 10 k nodes, and the trajectory optimisation for a 100 m
// route. The graphs are SYNTHETIC (no scan): each floor is a grid of corridors (the
// medial graph of a block layout: junctions every 6 m joined by chains of nodes 0.3 m
// apart, corridor widths 0.9-2.4 m drawn with a fixed seed), floors 3.4 m apart joined by
// two stair chains (20 StairTread nodes, 0.17 m risers). The reference peer for A* is a
// plain Dijkstra over the full (uncompressed) graph on the same cost.
//   bench_route [--quick | --trajectory]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "../native/tests/route/graph_builder.hpp"
#include "asiswalk/route/all_simple_paths.hpp"
#include "asiswalk/route/best_paths.hpp"
#include "asiswalk/route/trajectory.hpp"

using namespace asiswalk;
using namespace asiswalk::route;
using Clock = std::chrono::steady_clock;

namespace {

// Thread CPU time: the machine is shared, so wall time includes waiting for a core.
double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Building {
  env::NavGraph graph;
  std::vector<std::int32_t> junctions;  // candidate start/goal nodes
};

Building building(int grid, int floors, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> width(0.9f, 2.4f);
  test::GraphBuilder b;
  Building out;
  const float block = 6.0f, spacing = 0.3f, storey = 3.4f;
  std::vector<std::vector<std::int32_t>> floor_junctions(floors);
  for (int f = 0; f < floors; ++f) {
    const float z = storey * f;
    std::vector<std::int32_t> j(grid * grid);
    for (int y = 0; y < grid; ++y)
      for (int x = 0; x < grid; ++x) j[x + grid * y] = b.node(block * x, block * y, z, 1.2f);
    for (int y = 0; y < grid; ++y)
      for (int x = 0; x < grid; ++x) {
        if (x + 1 < grid) b.chain(j[x + grid * y], j[x + 1 + grid * y], spacing, width(rng) / 2);
        if (y + 1 < grid) b.chain(j[x + grid * y], j[x + grid * (y + 1)], spacing, width(rng) / 2);
      }
    floor_junctions[f] = j;
    out.junctions.insert(out.junctions.end(), j.begin(), j.end());
  }
  // Stairs from floor f to f+1 at two corners, running along -y outside the grid.
  for (int f = 0; f + 1 < floors; ++f) {
    for (int corner : {0, grid - 1}) {
      const std::int32_t bottom = floor_junctions[f][corner];
      const std::int32_t top = floor_junctions[f + 1][corner];
      const float x = block * corner;
      std::int32_t prev = bottom;
      for (int k = 1; k <= 19; ++k) {
        const std::int32_t t = b.node(x + 0.6f, -0.28f * k, 3.4f * f + 0.17f * k, 0.6f, env::NodeKind::StairTread);
        b.edge(prev, t);
        prev = t;
      }
      b.edge(prev, top);
    }
  }
  out.graph = b.build();
  return out;
}

// Reference peer: Dijkstra over the full graph, same per-edge weight as path_cost.hpp.
double dijkstra(const env::NavGraph& g, const AllowedGraph& a, std::int32_t s, std::int32_t t,
                const PathPreference& p) {
  const std::size_t v = g.node_count();
  std::vector<double> dist(v, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[s] = 0;
  open.push({0, s});
  while (!open.empty()) {
    auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == t) return d;
    for (std::int32_t j = g.indptr[u]; j < g.indptr[u + 1]; ++j) {
      if (!a.edge_ok[j]) continue;
      const std::int32_t w = g.indices[j];
      const double n = 0.5 * (node_narrowness(g.node_radius[u], p) + node_narrowness(g.node_radius[w], p));
      const double nd = d + g.edge_length[j] * (p.beta_distance + p.beta_narrowness * n + 1e-6);
      if (nd < dist[w]) { dist[w] = nd; open.push({nd, w}); }
    }
  }
  return -1;
}

// A zig-zag corridor route of `legs` x `leg` metres (1.6 m wide, walls both sides every
// 5 cm, 0.1-2.0 m high) with a bin every 25 m against a wall.
struct LongRoute {
  env::NavGraph graph;
  std::vector<float> walls;
  std::vector<std::int32_t> path;
};
LongRoute long_route(int legs, float leg) {
  test::GraphBuilder b;
  LongRoute r;
  const float hw = 0.8f;
  float x = 0, y = 0;
  std::int32_t prev = b.node(x, y, 0, hw);
  std::vector<std::int32_t> corners{prev};
  for (int k = 0; k < legs; ++k) {
    const bool along_x = k % 2 == 0;
    const float nx = along_x ? x + leg : x, ny = along_x ? y : y + leg;
    const std::int32_t next = b.node(nx, ny, 0, hw);
    b.chain(prev, next, 0.3f, hw);
    // Staircase corridor: x-legs turn left (+y) at their end, y-legs turn right (+x).
    const float first = k == 0 ? -hw : hw;
    if (along_x) {
      test::add_wall(r.walls, x + first, y - hw, nx + hw, y - hw, 0);   // bottom (outer at the end)
      test::add_wall(r.walls, x - hw, y + hw, nx - hw, y + hw, 0);      // top (inner at the end)
      test::add_box(r.walls, x + leg / 2, y - hw, x + leg / 2 + 0.4f, y - hw + 0.4f, 0, 0.8f);
    } else {
      test::add_wall(r.walls, x + hw, y - hw, x + hw, ny - hw, 0);      // right (inner at the end)
      test::add_wall(r.walls, x - hw, y + hw, x - hw, ny + hw, 0);      // left (outer at the end)
    }
    x = nx;
    y = ny;
    prev = next;
  }
  r.graph = b.build();
  const auto res = all_simple_paths(r.graph, apply_constraints(r.graph, RouteConstraints{}), 0, prev, AllPathsOptions{});
  r.path = res.paths.at(0).nodes;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool only_trajectory = argc > 1 && std::strcmp(argv[1], "--trajectory") == 0;
  std::printf("# bench_route: synthetic multi-floor medial graphs (see the header comment)\n"
              "# times are thread CPU ms per query (mean of 10 random junction pairs, fixed seed);\n"
              "# dfs_paths = |V^W| enumerated before the bound (1 s), astar = A* k=1 incl. the\n"
              "# junction-graph reduction, dijk = plain Dijkstra peer, yen4 = the 4 best paths\n");
  std::printf("%-8s %7s %8s | %12s %9s %6s | %10s %10s %10s %10s\n", "floors", "grid", "nodes",
              "dfs_paths", "dfs_ms", "bound", "astar_ms", "dijk_ms", "yen4_ms", "same_cost");
  struct Size { int floors, grid; };
  std::vector<Size> sizes = {{1, 2}, {1, 3}, {1, 4}, {2, 6}, {3, 8}, {5, 8}};
  if (quick) sizes = {{1, 3}, {5, 8}};
  if (only_trajectory) sizes.clear();
  PathPreference pref;
  pref.beta_distance = 0.6f;
  pref.beta_narrowness = 0.4f;
  for (const Size& sz : sizes) {
    const Building bl = building(sz.grid, sz.floors, 7);
    const auto& g = bl.graph;
    const auto allowed = apply_constraints(g, RouteConstraints{});
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::size_t> pick(0, bl.junctions.size() - 1);
    const int queries = 10;
    double dfs_ms = 0, astar_ms = 0, dijk_ms = 0, yen_ms = 0;
    std::int64_t dfs_paths = 0;
    int bounds = 0, same = 0;
    for (int q = 0; q < queries; ++q) {
      const std::int32_t s = bl.junctions[pick(rng)];
      std::int32_t t = bl.junctions[pick(rng)];
      if (t == s) t = bl.junctions[(pick(rng) + 1) % bl.junctions.size()];
      AllPathsOptions ao;
      ao.preference = pref;
      ao.time_limit_s = quick ? 0.2 : 1.0;
      double c0 = cpu_ms();
      const auto all = all_simple_paths(g, allowed, s, t, ao);
      dfs_ms += cpu_ms() - c0;
      dfs_paths += all.path_count;
      bounds += all.bound_hit;
      BestPathsOptions bo;
      bo.preference = pref;
      c0 = cpu_ms();
      const auto best = best_paths(g, allowed, s, t, bo);
      astar_ms += cpu_ms() - c0;
      c0 = cpu_ms();
      const double ref = dijkstra(g, allowed, s, t, pref);
      dijk_ms += cpu_ms() - c0;
      same += std::fabs(best.paths.at(0).weighted - ref) <= 1e-6 * std::max(1.0, ref);
      bo.k = 4;
      c0 = cpu_ms();
      best_paths(g, allowed, s, t, bo);
      yen_ms += cpu_ms() - c0;
    }
    std::printf("%-8d %7d %8zu | %12.0f %9.1f %3d/%-2d | %10.3f %10.3f %10.2f %7d/%-2d\n", sz.floors,
                sz.grid, g.node_count(), static_cast<double>(dfs_paths) / queries, dfs_ms / queries, bounds,
                queries, astar_ms / queries, dijk_ms / queries, yen_ms / queries, same, queries);
  }
  // Trajectory optimisation along a 100 m route (10 legs of 10 m, 9 corners, 5 bins).
  const LongRoute lr = long_route(10, 10.0f);
  TrajectoryOptions to;
  const int reps = quick ? 3 : 10;
  double best_ms = 1e9, sum_ms = 0, best_wall = 1e9;
  TrajectoryResult tr;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = Clock::now();
    const double c0 = cpu_ms();
    tr = walking_trajectory(lr.graph, lr.path.data(), lr.path.size(), lr.walls.data(), lr.walls.size() / 3, to);
    const double ms = cpu_ms() - c0;
    best_wall = std::min(best_wall, ms_since(t0));
    best_ms = std::min(best_ms, ms);
    sum_ms += ms;
  }
  std::printf("\ntrajectory: route %.1f m (%zu nodes), %zu obstacle points, spacing %.2f m -> %zu samples, "
              "length %.1f m, min clearance %.3f m (needed %.2f)\n",
              tr.initial_length_m, lr.path.size(), lr.walls.size() / 3, to.spacing_m,
              tr.heading_deg.size(), tr.length_m, tr.min_clearance_m, to.half_width_m + to.margin_m);
  std::printf("trajectory cpu_ms: best %.2f, mean %.2f over %d runs (best wall %.2f ms)\n", best_ms,
              sum_ms / reps, reps, best_wall);
  return 0;
}
