#include <doctest/doctest.h>

#include <cmath>

#include "asiswalk/env/build_nav_graph.hpp"
#include "asiswalk/env/surface_image.hpp"
#include "asiswalk/error.hpp"
#include "env/graph_checks.hpp"
#include "env/synthetic.hpp"

using namespace asiswalk;
using namespace asiswalk::env;
using namespace asiswalk::test;

namespace {
NavGraphResult build(const LabelledCloud& c, const std::vector<std::uint8_t>& tread = {},
                     const NavGraphOptions& o = {}) {
  return build_nav_graph(c.xyz.data(), c.size(), c.label.data(), c.surfaces, tread, o);
}
}  // namespace

TEST_CASE("distance_to_edge is the Euclidean distance to the nearest empty cell") {
  ImageGrid g = make_image_grid(0, 0, 0.95f, 0.45f, 0.1f, 0);  // 10 x 5 cells
  REQUIRE(g.nx == 10);
  REQUIRE(g.ny == 5);
  std::vector<std::uint8_t> mask(50, 1);
  auto d = distance_to_edge(mask, g);
  CHECK(d[g.index(0, 0)] == doctest::Approx(1.0f));
  CHECK(d[g.index(5, 2)] == doctest::Approx(3.0f));  // the border counts as an edge
  mask[g.index(5, 2)] = 0;
  d = distance_to_edge(mask, g);
  CHECK(d[g.index(6, 3)] == doctest::Approx(std::sqrt(2.0f)));
}

TEST_CASE("fill_small_holes fills a scan gap but keeps large holes and holes with an obstacle") {
  ImageGrid g = make_image_grid(0, 0, 1.99f, 1.99f, 0.1f, 0);  // 20 x 20
  std::vector<std::uint8_t> mask(400, 1), keep(400, 0);
  mask[g.index(3, 3)] = 0;                               // 1-cell gap
  for (int y = 8; y < 14; ++y)
    for (int x = 8; x < 14; ++x) mask[g.index(x, y)] = 0;  // 36 cells
  mask[g.index(16, 4)] = mask[g.index(16, 5)] = 0;       // small, but a bin stands in it
  keep[g.index(16, 4)] = 1;
  std::size_t filled = fill_small_holes(mask, g, 10, keep);
  CHECK(filled == 1);
  CHECK(mask[g.index(3, 3)] == 1);
  CHECK(mask[g.index(10, 10)] == 0);
  CHECK(mask[g.index(16, 5)] == 0);
}

TEST_CASE("Zhang-Suen thins a bar to its centre line") {
  ImageGrid g = make_image_grid(0, 0, 2.99f, 0.69f, 0.1f, 0);  // 30 x 7
  std::vector<std::uint8_t> mask(g.nx * g.ny, 0);
  for (int y = 1; y < 6; ++y)
    for (int x = 1; x < 29; ++x) mask[g.index(x, y)] = 1;
  auto s = thin_zhang_suen(mask, g);
  int on = 0, centre = 0;
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x)
      if (s[g.index(x, y)]) {
        ++on;
        if (y == 3) ++centre;
      }
  CHECK(centre >= 20);
  CHECK(on < 40);
}

TEST_CASE("L corridor: connected around the corner, across the threshold, around the bin") {
  LCorridor s = make_l_corridor();
  NavGraphResult r = build(s.cloud);
  const NavGraph& g = r.graph;
  REQUIRE(g.node_count() > 20);
  CHECK(g.indptr.size() == g.node_count() + 1);
  CHECK(g.edge_region_centroid.size() == 3 * g.indices.size());
  std::vector<int> comp = components(g);
  int a = nearest_node(g, 0.5f, 0.6f, 0), b = nearest_node(g, 5.4f, 4.8f, 0);
  CHECK(comp[a] == comp[b]);
  // Clear width: the node in the middle of leg 1, away from the bin and the corner.
  int mid = nearest_node(g, 3.5f, 0.6f, 0);
  CHECK(std::abs(g.node_position[3 * mid + 1] - 0.6f) < 0.06f);
  CHECK(2 * g.node_radius[mid] == doctest::Approx(s.width).epsilon(0.05 / 1.2));
  // The bin: no node in its footprint, and nodes beside it see it.
  for (std::size_t v = 0; v < g.node_count(); ++v) {
    float x = g.node_position[3 * v], y = g.node_position[3 * v + 1];
    bool inside = x > s.bin_x0 && x < s.bin_x1 && y > s.bin_y0 && y < s.bin_y1;
    CHECK_FALSE(inside);
  }
  int beside = nearest_node(g, 0.5f * (s.bin_x0 + s.bin_x1), 0.85f, 0);
  float to_bin = g.node_position[3 * beside + 1] - s.bin_y1;
  CHECK(g.node_radius[beside] == doctest::Approx(to_bin).epsilon(0.25));
  CHECK(g.node_radius[beside] < 0.5f);
  // The threshold is its own surface and the graph crosses it.
  bool on_threshold = false, into = false, out = false;
  for (std::size_t v = 0; v < g.node_count(); ++v) {
    if (g.node_surface[v] != 1) continue;
    on_threshold = true;
    CHECK(g.node_position[3 * v + 2] == doctest::Approx(0.02f).epsilon(0.005 / 0.02));
    for (int e = g.indptr[v]; e < g.indptr[v + 1]; ++e) {
      if (g.node_surface[g.indices[e]] == 0) into = true;
      if (g.node_surface[g.indices[e]] == 2) out = true;
    }
  }
  CHECK(on_threshold);
  CHECK(into);
  CHECK(out);
  CHECK_FALSE(r.obstacle_point_indices.empty());
}

TEST_CASE("edges are symmetric, with lengths, rises and a region centroid between the nodes") {
  LCorridor s = make_l_corridor();
  const NavGraph g = build(s.cloud).graph;
  for (std::size_t v = 0; v < g.node_count(); ++v)
    for (int e = g.indptr[v]; e < g.indptr[v + 1]; ++e) {
      int w = g.indices[e];
      bool back = false;
      for (int f = g.indptr[w]; f < g.indptr[w + 1]; ++f) back |= g.indices[f] == int(v);
      CHECK(back);
      const float* p = &g.node_position[3 * v];
      const float* q = &g.node_position[3 * w];
      float d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                          (p[2] - q[2]) * (p[2] - q[2]));
      CHECK(g.edge_length[e] == doctest::Approx(d));
      CHECK(g.edge_rise[e] == doctest::Approx(q[2] - p[2]));
      const float* c = &g.edge_region_centroid[3 * e];
      float dc = std::hypot(c[0] - p[0], c[1] - p[1]) + std::hypot(c[0] - q[0], c[1] - q[1]);
      CHECK(dc <= std::hypot(p[0] - q[0], p[1] - q[1]) + 0.2f);
    }
}

TEST_CASE("stairs: treads joined bottom to top, kind StairTread, steps within h_v") {
  Stairs s = make_stairs(10, 0.17f, 0.28f, 1.0f);
  std::vector<std::uint8_t> tread(s.cloud.surfaces, 0);
  for (int n = 1; n < s.steps; ++n) tread[n] = 1;
  const NavGraph g = build(s.cloud, tread).graph;
  std::vector<int> comp = components(g);
  int bottom = nearest_node(g, -1.0f, 0.5f, 0);
  int top = nearest_node(g, (s.steps - 1) * s.tread + 1.0f, 0.5f, s.steps * s.riser);
  CHECK(comp[bottom] == comp[top]);
  for (int n = 1; n < s.steps; ++n) {
    bool found = false;
    for (std::size_t v = 0; v < g.node_count(); ++v)
      if (g.node_surface[v] == n) {
        found = true;
        CHECK(g.node_kind[v] == int(NodeKind::StairTread));
        CHECK(g.node_position[3 * v + 2] == doctest::Approx(n * s.riser).epsilon(0.01));
      }
    CHECK(found);
  }
  for (std::size_t e = 0; e < g.indices.size(); ++e) CHECK(std::abs(g.edge_rise[e]) <= 0.2f);
  // A step above the walkable height cuts the flight.
  NavGraphOptions low;
  low.max_step_height = 0.12f;
  const NavGraph cut = build(s.cloud, tread, low).graph;
  std::vector<int> comp2 = components(cut);
  CHECK(comp2[nearest_node(cut, -1.0f, 0.5f, 0)] !=
        comp2[nearest_node(cut, (s.steps - 1) * s.tread + 1.0f, 0.5f, s.steps * s.riser)]);
}

TEST_CASE("ramp nodes carry the local slope and kind Ramp; landings are Floor") {
  RampScene r = make_ramp(6.0f);
  const NavGraph g = build(r.cloud).graph;
  int mid = nearest_node(g, 0.5f * r.run, 0.75f, 0.5f * r.rise);
  CHECK(g.node_kind[mid] == int(NodeKind::Ramp));
  CHECK(g.node_slope_deg[mid] == doctest::Approx(6.0f).epsilon(0.5 / 6.0));
  int landing = nearest_node(g, -1.0f, 0.75f, 0);
  CHECK(g.node_kind[landing] == int(NodeKind::Floor));
  std::vector<int> comp = components(g);
  CHECK(comp[landing] == comp[nearest_node(g, r.run + 1.0f, 0.75f, r.rise)]);
}

TEST_CASE("build_nav_graph is deterministic") {
  LCorridor s = make_l_corridor();
  NavGraph a = build(s.cloud).graph, b = build(s.cloud).graph;
  CHECK(a.node_position == b.node_position);
  CHECK(a.indices == b.indices);
  CHECK(a.edge_region_centroid == b.edge_region_centroid);
}

TEST_CASE("bad input names the parameter; no walk surface gives an empty graph") {
  LCorridor s = make_l_corridor();
  NavGraphOptions o;
  o.cell_size = 0;
  CHECK_THROWS_WITH_AS(build(s.cloud, {}, o), doctest::Contains("NavGraphOptions.cell_size"),
                       ParameterError);
  o = {};
  o.body_band_min = 2.0f;
  CHECK_THROWS_WITH_AS(build(s.cloud, {}, o), doctest::Contains("body_band_min"), ParameterError);
  o = {};
  o.node_spacing = std::nanf("");
  CHECK_THROWS_AS(build(s.cloud, {}, o), ParameterError);
  LabelledCloud bad = s.cloud;
  bad.label[5] = 7;
  CHECK_THROWS_WITH_AS(build(bad), doctest::Contains("point_surface"), ParameterError);
  CHECK_THROWS_AS(build(s.cloud, {1, 0}), ParameterError);
  LabelledCloud none = s.cloud;
  for (auto& l : none.label) l = -1;
  NavGraphResult empty = build(none);
  CHECK(empty.graph.node_count() == 0);
  CHECK(empty.graph.indptr.size() == 1);
  NavGraphResult nothing = build_nav_graph(nullptr, 0, nullptr, 0, {});
  CHECK(nothing.graph.node_count() == 0);
  // NaN points are ignored, not a crash.
  LabelledCloud nan = s.cloud;
  for (std::size_t i = 0; i < nan.size(); i += 3) nan.xyz[3 * i] = std::nanf("");
  CHECK(build(nan).graph.node_count() > 0);
}
