#include <doctest/doctest.h>

#include <cmath>

#include "asiswalk/error.hpp"
#include "asiswalk/sim/scanner_sim.hpp"

using namespace asiswalk;
using namespace asiswalk::sim;

TEST_CASE("floor scan: points on the plane with the requested range noise") {
  std::vector<OrientedBox> boxes{axis_box(-10, -10, -0.2f, 10, 10, 0)};
  ScanOptions o;
  o.horizontal_step_deg = 1.0;
  o.vertical_step_deg = 1.0;
  o.range_noise_sigma = 0.0025;
  auto r = simulate_scan(boxes, {0, 0, 1.5f}, o);
  REQUIRE(r.point_count() > 1000);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.point_count(); ++i) {
    float x = r.positions[3 * i], y = r.positions[3 * i + 1], z = r.positions[3 * i + 2];
    CHECK(std::fabs(z) < 0.05f);
    // Near the station the ray is close to vertical, so the range error is a z error.
    if (x * x + y * y < 1.0f) sum += z, sum2 += z * z, ++n;
  }
  REQUIRE(n > 50);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::fabs(mean) < 0.001);
  CHECK(sd > 0.0015);
  CHECK(sd < 0.0035);
  // Only downward rays hit; upward ones miss.
  CHECK(r.point_count() < r.rays_cast / 2 + 400);
}

TEST_CASE("occlusion: a pillar hides the wall behind it; density falls with range") {
  std::vector<OrientedBox> boxes{axis_box(5, -5, 0, 5.2f, 5, 3), axis_box(2, -0.25f, 0, 2.5f, 0.25f, 3)};
  ScanOptions o;
  o.horizontal_step_deg = 0.5;
  o.vertical_step_deg = 0.5;
  o.min_elevation_deg = -30;
  o.max_elevation_deg = 30;
  auto r = simulate_scan(boxes, {0, 0, 1.5f}, o);
  std::size_t shadow = 0, near = 0, far = 0;
  for (std::size_t i = 0; i < r.point_count(); ++i) {
    float x = r.positions[3 * i], y = r.positions[3 * i + 1];
    if (x > 4.9f && std::fabs(y) < 0.5f) ++shadow;  // wall points in the pillar's shadow
    if (x > 4.9f && std::fabs(y) < 1.5f && std::fabs(y) > 0.9f) ++near;
    if (x > 4.9f && std::fabs(y) > 3.5f && std::fabs(y) < 4.1f) ++far;
  }
  CHECK(shadow == 0);
  CHECK(near > far);
}

TEST_CASE("deterministic whatever the thread count; oriented ramp slab") {
  std::vector<OrientedBox> boxes{ramp_slab_x(0, 0, 3, 3 * std::tan(6 * 3.14159265f / 180), -1, 1, 0.2f)};
  ScanOptions o;
  o.horizontal_step_deg = 0.5;
  o.vertical_step_deg = 0.5;
  o.threads = 1;
  auto a = simulate_scan(boxes, {1.5f, 0, 2}, o);
  o.threads = 2;
  auto b = simulate_scan(boxes, {1.5f, 0, 2}, o);
  CHECK(a.positions == b.positions);
  REQUIRE(a.point_count() > 100);
  // Top-face points lie on z = x tan 6 deg.
  int top = 0;
  for (std::size_t i = 0; i < a.point_count(); ++i) {
    float x = a.positions[3 * i], y = a.positions[3 * i + 1], z = a.positions[3 * i + 2];
    if (x > 0.2f && x < 2.8f && std::fabs(y) < 0.8f) {
      CHECK(std::fabs(z - x * std::tan(6 * 3.14159265f / 180)) < 0.02f);
      ++top;
    }
  }
  CHECK(top > 100);
}

TEST_CASE("bad input names the parameter") {
  std::vector<OrientedBox> boxes{axis_box(0, 0, 0, 1, 1, 1)};
  ScanOptions o;
  o.horizontal_step_deg = 0;
  CHECK_THROWS_AS(simulate_scan(boxes, {0, 0, 2}, o), ParameterError);
  CHECK_THROWS_AS(simulate_scan({}, {0, 0, 2}, {}), ParameterError);
  CHECK_THROWS_AS(simulate_scan(boxes, {}, {}), ParameterError);
  auto bad = boxes;
  bad[0].half[1] = -1;
  CHECK_THROWS_AS(simulate_scan(bad, {0, 0, 2}, {}), ParameterError);
  bad = boxes;
  bad[0].axes[0] = 2;
  CHECK_THROWS_AS(simulate_scan(bad, {0, 0, 2}, {}), ParameterError);
}
