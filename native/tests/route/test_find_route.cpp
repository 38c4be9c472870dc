// find_route: snapping, unreachable goals with their components, a start inside a wall.
#include <doctest/doctest.h>

#include "asiswalk/route/find_route.hpp"
#include "graph_builder.hpp"

using namespace asiswalk;
using namespace asiswalk::route;

TEST_CASE("a corridor route: snapped ends, path, trajectory") {
  auto c = test::l_corridor(8.0f, 6.0f, 1.6f);
  const float start[3] = {0.1f, 0.1f, 0.0f}, goal[3] = {8.0f, 5.95f, 0.3f};
  const auto r = find_route(c.graph, c.walls.data(), c.walls.size() / 3, start, goal, RouteOptions{});
  REQUIRE(r.failure == RouteFailure::None);
  CHECK(r.start.node == c.start);
  CHECK(r.goal.node == c.goal);
  CHECK(r.dfs_path_count == 1);
  CHECK_FALSE(r.bound_hit);
  REQUIRE(r.paths.paths.size() == 1);
  CHECK(r.paths.paths[0].cost.length_m == doctest::Approx(14.0).epsilon(1e-4));
  CHECK(r.trajectory.positions.size() > 300);
  CHECK_NOTHROW(throw_if_failed(r));
}

TEST_CASE("unreachable: separate components are named with node counts and boxes") {
  test::GraphBuilder gb;
  test::add_grid(gb, 3, 3, 1.0f, 0, 1.0f);           // component 0: 9 nodes at x 0..2
  test::add_grid(gb, 2, 2, 1.0f, 0, 1.0f, 10, 0);    // component 1: 4 nodes at x 10..11
  const auto g = gb.build();
  const float s[3] = {0, 0, 0}, t[3] = {11, 1, 0};
  const auto r = find_route(g, nullptr, 0, s, t, RouteOptions{});
  CHECK(r.failure == RouteFailure::Disconnected);
  CHECK(r.start_component.node_count == 9);
  CHECK(r.goal_component.node_count == 4);
  CHECK(r.goal_component.bbox_min[0] == doctest::Approx(10.0f));
  CHECK(r.goal_component.centroid[0] == doctest::Approx(10.5f));
  CHECK_FALSE(r.separated_by_constraints);
  CHECK(r.message.find("9 nodes") != std::string::npos);
  CHECK(r.message.find("4 nodes") != std::string::npos);
  CHECK(r.trajectory.positions.empty());
  CHECK_THROWS_AS(throw_if_failed(r), RouteError);
}

TEST_CASE("unreachable under step_free: stairs are the only way") {
  test::GraphBuilder gb;
  const std::int32_t a = gb.node(0, 0, 0, 1.0f);
  std::int32_t prev = a;
  for (int k = 1; k <= 4; ++k) {
    const std::int32_t id = gb.node(0.3f * k, 0, 0.17f * k, 0.6f, env::NodeKind::StairTread);
    gb.edge(prev, id);
    prev = id;
  }
  const std::int32_t b = gb.node(1.5f, 0, 0.68f, 1.0f);
  gb.edge(prev, b);
  const auto g = gb.build();
  const float s[3] = {0, 0, 0}, t[3] = {1.5f, 0, 0.68f};
  RouteOptions o;
  o.constraints.step_free = true;
  const auto r = find_route(g, nullptr, 0, s, t, o);
  CHECK(r.failure == RouteFailure::Disconnected);
  CHECK(r.separated_by_constraints);
  CHECK(r.message.find("under the constraints") != std::string::npos);
  // Starting on a tread is excluded outright.
  const float on_tread[3] = {0.6f, 0, 0.34f};
  const auto e = find_route(g, nullptr, 0, on_tread, t, o);
  CHECK(e.failure == RouteFailure::StartExcluded);
  CHECK(e.message.find("stair tread") != std::string::npos);
}

TEST_CASE("off the walk surface and inside a wall") {
  auto c = test::l_corridor(8.0f, 6.0f, 1.6f);
  const float goal[3] = {8.0f, 6.0f, 0.0f};
  const float far[3] = {3.0f, 3.0f, 0.0f};  // 2.2 m beside the corridor (inside the block)
  auto r = find_route(c.graph, c.walls.data(), c.walls.size() / 3, far, goal, RouteOptions{});
  CHECK(r.failure == RouteFailure::StartOffSurface);
  CHECK(r.message.find("not on a walk surface") != std::string::npos);
  // 0.95 m from the medial line, 0.15 m beyond the wall face y = 0.8: inside the wall.
  const float in_wall[3] = {3.0f, 0.95f, 0.0f};
  r = find_route(c.graph, c.walls.data(), c.walls.size() / 3, in_wall, goal, RouteOptions{});
  CHECK(r.failure == RouteFailure::StartInObstacle);
  // The same point without the wall points snaps to the corridor.
  r = find_route(c.graph, nullptr, 0, in_wall, goal, RouteOptions{});
  CHECK(r.failure == RouteFailure::None);
  // Just inside the corridor it snaps.
  const float near_wall[3] = {3.0f, 0.6f, 0.0f};
  r = find_route(c.graph, c.walls.data(), c.walls.size() / 3, near_wall, goal, RouteOptions{});
  CHECK(r.failure == RouteFailure::None);
  const float below[3] = {3.0f, 0.0f, -1.5f};
  r = find_route(c.graph, c.walls.data(), c.walls.size() / 3, goal, below, RouteOptions{});
  CHECK(r.failure == RouteFailure::GoalOffSurface);
}

TEST_CASE("auto falls back to A* when the DFS hits its bound") {
  test::GraphBuilder gb;
  const auto ids = test::add_grid(gb, 6, 6, 1.0f, 0, 1.0f);
  const auto g = gb.build();
  const float s[3] = {0, 0, 0}, t[3] = {5, 5, 0};
  RouteOptions o;
  o.max_paths = 50;
  o.k_alternatives = 2;
  o.with_trajectory = false;
  const auto r = find_route(g, nullptr, 0, s, t, o);
  REQUIRE(r.failure == RouteFailure::None);
  CHECK(r.bound_hit);
  CHECK(r.dfs_path_count == 50);
  CHECK(r.method_used == PathMethod::AStar);
  REQUIRE(r.paths.paths.size() == 3);
  CHECK(r.paths.paths[0].cost.length_m == doctest::Approx(10.0));
  CHECK(r.paths.paths[2].cost.length_m == doctest::Approx(10.0));
  CHECK(r.trajectory.positions.empty());
}
