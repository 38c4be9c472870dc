#include <doctest/doctest.h>

#include <cmath>

#include "asiswalk/env/tread_boundary.hpp"
#include "asiswalk/error.hpp"
#include "env/synthetic.hpp"

using namespace asiswalk;
using namespace asiswalk::env;
using namespace asiswalk::test;

TEST_CASE("convex_hull_xy gives the corners counter-clockwise") {
  std::vector<float> p = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, 0, 0.5f, 0, 0};
  auto h = convex_hull_xy(p.data(), {0, 1, 2, 3, 4, 5});
  REQUIRE(h.size() == 4);
  CHECK(h[0] == 0);
  CHECK(h[1] == 1);
  CHECK(h[2] == 2);
  CHECK(h[3] == 3);
}

TEST_CASE("RDP drops vertices within the tolerance of an edge and keeps corners") {
  // A square with one near-collinear vertex on each side.
  std::vector<float> xy = {0, 0, 0.5f, 0.002f, 1, 0, 1, 1, 0.5f, 1.03f, 0, 1};
  auto k = simplify_closed_polygon(xy, 2, 0.005f);
  CHECK(k == std::vector<std::int32_t>{0, 2, 3, 4, 5});
}

TEST_CASE("tread boundary recovers the tread's edges that W_{m,n} missed (§3.4)") {
  Stairs s = make_stairs(6, 0.17f, 0.28f, 1.0f);
  LabelledCloud& c = s.cloud;
  // PCA tilts normals within ~3 cm of an edge: those tread points are not walk surface.
  const int n = 3;  // tread 3: x in [0.56, 0.84], z = 0.51
  const float x0 = (n - 1) * s.tread, x1 = n * s.tread;
  std::vector<std::int32_t> tread;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.label[i] != n) continue;
    float x = c.xyz[3 * i], y = c.xyz[3 * i + 1];
    if (x < x0 + 0.03f || x > x1 - 0.03f || y < 0.03f || y > s.width - 0.03f) continue;
    tread.push_back(std::int32_t(i));
  }
  KdIndex<3> index(c.xyz.data(), c.size(), 3);
  TreadBoundary b = tread_boundary(c.xyz.data(), c.size(), index, tread);
  REQUIRE(b.polygon.size() >= 12);
  CHECK(b.added > 0);
  CHECK(b.height == doctest::Approx(n * s.riser).epsilon(0.003 / 0.51));
  float xmin = 1e9f, xmax = -1e9f, ymin = 1e9f, ymax = -1e9f;
  for (std::size_t v = 0; v < b.polygon.size() / 3; ++v) {
    xmin = std::min(xmin, b.polygon[3 * v]);
    xmax = std::max(xmax, b.polygon[3 * v]);
    ymin = std::min(ymin, b.polygon[3 * v + 1]);
    ymax = std::max(ymax, b.polygon[3 * v + 1]);
    CHECK(b.polygon[3 * v + 2] == b.height);
  }
  CHECK(std::abs(xmin - x0) < 0.01f);
  CHECK(std::abs(xmax - x1) < 0.01f);
  CHECK(std::abs(ymin - 0.0f) < 0.01f);
  CHECK(std::abs(ymax - s.width) < 0.01f);
  // Without step 2 the hull stays 3 cm inside.
  std::vector<float> xy;
  for (auto i : tread) xy.insert(xy.end(), {c.xyz[3 * i], c.xyz[3 * i + 1]});
  float hx = 1e9f;
  for (auto i : convex_hull_xy(c.xyz.data(), tread)) hx = std::min(hx, c.xyz[3 * i]);
  CHECK(hx > x0 + 0.02f);
}

TEST_CASE("tread boundary rejects bad options and indices") {
  Stairs s = make_stairs(3);
  KdIndex<3> index(s.cloud.xyz.data(), s.cloud.size(), 3);
  TreadBoundaryOptions o;
  o.neighbours = 0;
  CHECK_THROWS_WITH_AS(tread_boundary(s.cloud.xyz.data(), s.cloud.size(), index, {0}, o),
                       doctest::Contains("TreadBoundaryOptions.neighbours"), ParameterError);
  CHECK_THROWS_AS(tread_boundary(s.cloud.xyz.data(), s.cloud.size(), index, {-1}),
                  ParameterError);
  CHECK(tread_boundary(s.cloud.xyz.data(), s.cloud.size(), index, {}).polygon.empty());
}
