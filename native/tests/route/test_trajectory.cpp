// The walking trajectory S^O (method §4.2): through node centres and region centroids
// at pelvis height, smoothed, clear of wall/obstacle points.
#include <doctest/doctest.h>

#include <cmath>

#include "asiswalk/error.hpp"
#include "asiswalk/route/all_simple_paths.hpp"
#include "asiswalk/route/trajectory.hpp"
#include "graph_builder.hpp"

using namespace asiswalk;
using namespace asiswalk::route;

namespace {

std::vector<std::int32_t> shortest(const env::NavGraph& g, std::int32_t s, std::int32_t t) {
  const auto r = all_simple_paths(g, apply_constraints(g, RouteConstraints{}), s, t, AllPathsOptions{});
  REQUIRE_FALSE(r.paths.empty());
  return r.paths[0].nodes;
}

double min_plan_distance(const std::vector<float>& positions, const std::vector<float>& pts,
                         const std::vector<float>& surface, float lo, float hi) {
  double best = 1e9;
  for (std::size_t k = 0; k < positions.size() / 3; ++k)
    for (std::size_t j = 0; j < pts.size() / 3; ++j) {
      const double above = pts[3 * j + 2] - surface[k];
      if (above < lo || above > hi) continue;
      best = std::min(best, static_cast<double>(std::hypot(positions[3 * k] - pts[3 * j], positions[3 * k + 1] - pts[3 * j + 1])));
    }
  return best;
}

// Sum of squared turning angle per metre of a polyline resampled every `h`.
double bending(const std::vector<float>& p) {
  double sum = 0;
  const std::size_t n = p.size() / 3;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double ax = p[3 * k] - p[3 * k - 3], ay = p[3 * k + 1] - p[3 * k - 2];
    const double bx = p[3 * k + 3] - p[3 * k], by = p[3 * k + 4] - p[3 * k + 1];
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    if (la < 1e-9 || lb < 1e-9) continue;
    const double turn = std::atan2(ax * by - ay * bx, ax * bx + ay * by);
    sum += turn * turn / (0.5 * (la + lb));
  }
  return sum;
}

// Raw S^O resampled at the same spacing as the output, for a fair curvature comparison.
std::vector<float> resample(const std::vector<float>& p, double h) {
  std::vector<float> out;
  const std::size_t n = p.size() / 3;
  double carry = 0;
  out.insert(out.end(), p.begin(), p.begin() + 3);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double dx = p[3 * k + 3] - p[3 * k], dy = p[3 * k + 4] - p[3 * k + 1], dz = p[3 * k + 5] - p[3 * k + 2];
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    double t = h - carry;
    while (t <= len) {
      const double u = t / len;
      out.insert(out.end(), {static_cast<float>(p[3 * k] + u * dx), static_cast<float>(p[3 * k + 1] + u * dy),
                             static_cast<float>(p[3 * k + 2] + u * dz)});
      t += h;
    }
    carry = len - (t - h);
  }
  return out;
}

}  // namespace

TEST_CASE("L corridor with a bin: clearance kept, smoother than the raw S^O, fixed spacing") {
  auto c = test::l_corridor(8.0f, 6.0f, 1.6f);
  // A bin 0.4 x 0.4 m, 0.8 m high against the outer wall before the corner.
  test::add_box(c.walls, 4.0f, -0.8f, 4.4f, -0.4f, 0, 0.8f);
  const auto path = shortest(c.graph, c.start, c.goal);
  TrajectoryOptions o;
  const auto t = walking_trajectory(c.graph, path.data(), path.size(), c.walls.data(), c.walls.size() / 3, o);
  const std::size_t n = t.positions.size() / 3;
  REQUIRE(n > 100);
  CHECK(t.initial_points.size() == 3 * (2 * path.size() - 1));
  CHECK(t.initial_points[2] == doctest::Approx(0.9f));
  // Pelvis at h_p above a flat floor; ends at the start and goal node centres.
  for (std::size_t k = 0; k < n; ++k) CHECK(t.positions[3 * k + 2] == doctest::Approx(0.9f));
  CHECK(t.positions[0] == doctest::Approx(0.0f));
  CHECK(t.positions[3 * n - 3] == doctest::Approx(8.0f));
  CHECK(t.positions[3 * n - 2] == doctest::Approx(6.0f));
  // Fixed spacing (the last step may be shorter).
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double d = std::hypot(t.positions[3 * k] - t.positions[3 * k - 3], t.positions[3 * k + 1] - t.positions[3 * k - 2]);
    CHECK(d == doctest::Approx(0.1).epsilon(0.05));
  }
  // Clearance: half width + margin = 0.35 m from every wall and bin point in the body band.
  const double clear = min_plan_distance(t.positions, c.walls, t.surface_height, 0.25f, 2.0f);
  CHECK(clear >= 0.35 - 2e-3);
  CHECK(t.tight_samples == 0);
  CHECK(t.min_clearance_m == doctest::Approx(clear).epsilon(1e-3));
  // The bin (its inner face at y = -0.4) pushes the path to y >= -0.05 there.
  for (std::size_t k = 0; k < n; ++k)
    if (t.positions[3 * k] > 4.0f && t.positions[3 * k] < 4.4f) CHECK(t.positions[3 * k + 1] >= -0.05f - 1e-3f);
  // Smoother than the raw polyline, and shorter (it rounds the corner inside).
  const double raw_bend = bending(resample(t.initial_points, 0.1));
  const double bend = bending(t.positions);
  CHECK(bend < 0.5 * raw_bend);
  CHECK(t.length_m < t.initial_length_m);
  CHECK(t.length_m > t.initial_length_m - 1.0);
  // Headings: unit vectors, +x at the start, +y at the end.
  for (std::size_t k = 0; k < n; ++k)
    CHECK(std::hypot(t.headings[3 * k], t.headings[3 * k + 1]) == doctest::Approx(1.0));
  CHECK(std::fabs(t.heading_deg[0]) < 15.0f);
  CHECK(std::fabs(t.heading_deg[n - 1] - 90.0f) < 15.0f);
  // Deterministic.
  const auto again = walking_trajectory(c.graph, path.data(), path.size(), c.walls.data(), c.walls.size() / 3, o);
  CHECK(again.positions == t.positions);
}

TEST_CASE("without obstacle points the corner is cut no more than the corridor allows") {
  auto c = test::l_corridor(6.0f, 6.0f, 1.6f);
  const auto path = shortest(c.graph, c.start, c.goal);
  TrajectoryOptions o;
  const auto t = walking_trajectory(c.graph, path.data(), path.size(), nullptr, 0, o);
  // Node radius 0.8 m, clearance c = 0.35 m: within 0.45 m of a leg's medial line, or in the
  // rounded inner corner at least c from the wall corner (5.2, 0.8).
  double cut = 0;
  for (std::size_t k = 0; k < t.positions.size() / 3; ++k) {
    const double x = t.positions[3 * k], y = t.positions[3 * k + 1];
    const bool in_leg = std::fabs(y) <= 0.45 + 1e-3 || std::fabs(x - 6.0) <= 0.45 + 1e-3;
    const bool in_corner = x >= 5.2 && y <= 0.8 && std::hypot(x - 5.2, y - 0.8) >= 0.35 - 1e-3;
    CHECK((in_leg || in_corner));
    cut = std::max(cut, std::min(std::fabs(y), std::fabs(x - 6.0)));
  }
  CHECK(cut > 0.3);  // it does cut the corner
}

TEST_CASE("stairs: the trajectory follows the surface height") {
  test::GraphBuilder gb;
  const std::int32_t a = gb.node(0, 0, 0, 0.8f);
  std::int32_t prev = a;
  for (int k = 1; k <= 5; ++k) {
    const std::int32_t id = gb.node(0.3f * k, 0, 0.17f * k, 0.6f, env::NodeKind::StairTread);
    gb.edge(prev, id);
    prev = id;
  }
  const auto g = gb.build();
  std::vector<std::int32_t> path{0, 1, 2, 3, 4, 5};
  TrajectoryOptions o;
  o.pelvis_height_m = 0.95f;
  const auto t = walking_trajectory(g, path.data(), path.size(), nullptr, 0, o);
  const std::size_t n = t.surface_height.size();
  CHECK(t.surface_height[0] == doctest::Approx(0.0f));
  CHECK(t.surface_height[n - 1] == doctest::Approx(0.85f));
  for (std::size_t k = 0; k < n; ++k) CHECK(t.positions[3 * k + 2] == doctest::Approx(t.surface_height[k] + 0.95f));
  for (std::size_t k = 1; k < n; ++k) CHECK(t.surface_height[k] >= t.surface_height[k - 1] - 1e-6f);
}

TEST_CASE("stairs: the flight's own risers and nosings are no obstacle, walls and a post on a tread are") {
  // Treads every 0.3 m rising 0.17 m along +x between walls at y = +-0.6; the risers span
  // the full width, so their tops (up to 0.28 m above a sample on the pitch line 0.35 m
  // before them) would leave no clear path were they obstacles.
  test::GraphBuilder gb;
  std::int32_t prev = gb.node(0, 0, 0, 0.6f);
  for (int k = 1; k <= 6; ++k) {
    const std::int32_t id = gb.node(0.3f * k, 0, 0.17f * k, 0.6f, env::NodeKind::StairTread);
    gb.edge(prev, id);
    prev = id;
  }
  const auto g = gb.build();
  std::vector<std::int32_t> path{0, 1, 2, 3, 4, 5, 6};
  std::vector<float> pts, walls, post;
  for (int k = 1; k <= 6; ++k)  // riser k at x = 0.3 k - 0.15, from z = 0.17 (k - 1) to 0.17 k
    for (float y = -0.6f; y <= 0.6f; y += 0.05f)
      for (int j = 0; j <= 4; ++j) pts.insert(pts.end(), {0.3f * k - 0.15f, y, 0.17f * (k - 1) + 0.0425f * j});
  for (float x = -0.5f; x <= 2.2f; x += 0.05f)
    for (float z = 0; z <= 3.0f; z += 0.1f)
      for (float y : {-0.6f, 0.6f}) walls.insert(walls.end(), {x, y, z});
  for (float z = 0.51f; z <= 1.5f; z += 0.05f)  // a post standing on tread 3 (x 0.75..1.05)
    for (float d : {-0.02f, 0.02f}) post.insert(post.end(), {0.9f + d, 0.3f, z}), post.insert(post.end(), {0.9f, 0.3f + d, z});
  pts.insert(pts.end(), walls.begin(), walls.end());
  TrajectoryOptions o;
  const float c = o.half_width_m + o.margin_m;
  // Risers and walls only: the nearest obstacle is a wall, ~0.6 m away (were the risers
  // obstacles, samples would be held exactly c behind each riser top).
  const auto free = walking_trajectory(g, path.data(), path.size(), pts.data(), pts.size() / 3, o);
  CHECK(free.tight_samples == 0);
  CHECK(free.min_clearance_m > 0.55f);
  CHECK(free.min_clearance_m == doctest::Approx(min_plan_distance(free.positions, walls, free.surface_height, 0.25f, 2.0f)).epsilon(1e-3));
  pts.insert(pts.end(), post.begin(), post.end());
  const auto t = walking_trajectory(g, path.data(), path.size(), pts.data(), pts.size() / 3, o);
  CHECK(t.tight_samples == 0);
  CHECK(t.min_clearance_m >= c - 1e-4f);
  CHECK(min_plan_distance(t.positions, walls, t.surface_height, 0.25f, 2.0f) >= c - 1e-3);
  const double to_post = min_plan_distance(t.positions, post, t.surface_height, 0.25f, 2.0f);
  CHECK(to_post >= c - 1e-3);
  CHECK(to_post < 0.5);  // the post is what the route swerves around
  CHECK(t.min_clearance_m <= to_post + 1e-3);  // and it is reported as an obstacle
  CHECK(t.surface_height.back() == doctest::Approx(1.02f));
}

TEST_CASE("trajectory inputs are checked") {
  auto c = test::l_corridor(3.0f, 3.0f, 1.6f);
  std::vector<std::int32_t> bad{0, 5};  // not adjacent
  CHECK_THROWS_AS(walking_trajectory(c.graph, bad.data(), bad.size(), nullptr, 0, TrajectoryOptions{}), ParameterError);
  std::vector<std::int32_t> one{0};
  TrajectoryOptions o;
  o.spacing_m = 0;
  CHECK_THROWS_AS(walking_trajectory(c.graph, one.data(), 1, nullptr, 0, o), ParameterError);
  const auto single = walking_trajectory(c.graph, one.data(), 1, nullptr, 0, TrajectoryOptions{});
  CHECK(single.positions.size() == 3);  // one sample: start and goal are the same node
}
