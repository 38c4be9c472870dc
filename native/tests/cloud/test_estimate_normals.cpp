#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "asiswalk/cloud/estimate_normals.hpp"
#include "asiswalk/error.hpp"

using namespace asiswalk;
using namespace asiswalk::cloud;

namespace {
// A floor (z = 0) and a wall (x = 1) sampled every 2 cm with a little deterministic noise.
std::vector<float> floor_and_wall() {
  std::vector<float> p;
  unsigned s = 7;
  auto noise = [&] { s = s * 1664525u + 1013904223u; return ((s >> 8) / float(1 << 24) - 0.5f) * 0.002f; };
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) p.insert(p.end(), {0.02f * i, 0.02f * j, noise()});
  for (int j = 0; j < 50; ++j)
    for (int k = 5; k < 50; ++k) p.insert(p.end(), {1.1f + noise(), 0.02f * j, 0.02f * k});
  return p;
}
}  // namespace

TEST_CASE("floor normals point up, wall normals face the viewpoint, low curvature") {
  auto p = floor_and_wall();
  const std::size_t n = p.size() / 3;
  auto r = estimate_normals(p.data(), n);
  CHECK(r.degenerate == 0);
  // A floor point in the middle.
  std::size_t f = 25 * 50 + 25;
  CHECK(r.normals[3 * f + 2] > 0.99f);
  CHECK(r.curvature[f] < 0.01f);
  // Wall points: horizontal normals; with a viewpoint at x = 0.5 they face -x.
  float vp[3] = {0.5f, 0.5f, 1.5f};
  auto rv = estimate_normals(p.data(), n, {}, vp, 1);
  std::size_t w = 2500 + 25 * 45 + 20;
  CHECK(std::fabs(rv.normals[3 * w + 2]) < 0.1f);
  CHECK(rv.normals[3 * w] < -0.99f);
  // A ceiling seen from below faces down with a viewpoint.
  std::vector<float> ceil;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) ceil.insert(ceil.end(), {0.02f * i, 0.02f * j, 2.5f});
  auto rc = estimate_normals(ceil.data(), 400, {}, vp, 1);
  CHECK(rc.normals[3 * 210 + 2] < -0.99f);
  auto ru = estimate_normals(ceil.data(), 400);  // no viewpoint: up
  CHECK(ru.normals[3 * 210 + 2] > 0.99f);
}

TEST_CASE("per-point viewpoint, deterministic over threads") {
  auto p = floor_and_wall();
  const std::size_t n = p.size() / 3;
  float vps[6] = {0.5f, 0.5f, 1.5f, 2.0f, 0.5f, 1.5f};
  std::vector<std::int32_t> which(n, 1);  // everything seen from x = 2 (behind the wall)
  NormalEstimationOptions o;
  o.threads = 1;
  auto a = estimate_normals(p.data(), n, o, vps, 2, which.data());
  o.threads = 2;
  auto b = estimate_normals(p.data(), n, o, vps, 2, which.data());
  CHECK(a.normals == b.normals);
  std::size_t w = 2500 + 25 * 45 + 20;
  CHECK(a.normals[3 * w] > 0.99f);
}

TEST_CASE("degenerate neighbourhoods are NaN, not a crash; bad options throw") {
  // Collinear points, and an isolated point beyond the radius of everything else.
  std::vector<float> line;
  for (int i = 0; i < 30; ++i) line.insert(line.end(), {0.01f * i, 0, 0});
  line.insert(line.end(), {5, 5, 5});
  auto r = estimate_normals(line.data(), 31);
  CHECK(r.degenerate == 31);
  CHECK(std::isnan(r.normals[0]));
  CHECK(std::isnan(r.curvature[30]));
  CHECK(estimate_normals(line.data(), 0).normals.empty());
  NormalEstimationOptions o;
  o.k = 2;
  CHECK_THROWS_AS(estimate_normals(line.data(), 31, o), ParameterError);
  o = {};
  o.radius = -1;
  CHECK_THROWS_AS(estimate_normals(line.data(), 31, o), ParameterError);
  line[4] = NAN;
  CHECK_THROWS_AS(estimate_normals(line.data(), 31), ParameterError);
}
