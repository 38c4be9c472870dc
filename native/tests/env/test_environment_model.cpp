#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "asiswalk/env/build_environment_model.hpp"
#include "asiswalk/error.hpp"
#include "env/graph_checks.hpp"
#include "env/synthetic.hpp"

using namespace asiswalk;
using namespace asiswalk::env;
using namespace asiswalk::test;

namespace {
EnvironmentModel run(const std::vector<float>& xyz, const EnvironmentOptions& o = {},
                     Progress* progress = nullptr) {
  const double origin[3] = {0, 0, 0};
  return build_environment_model(xyz.data(), xyz.size() / 3, origin, nullptr, 0, nullptr, o,
                                 progress);
}
}  // namespace

TEST_CASE("the whole §3 pipeline on unlabelled stairs: surfaces, flight, connected graph") {
  Stairs s = make_stairs(8, 0.16f, 0.28f, 1.2f);
  Progress::Callback cb = [](double f, const std::string&) { return f >= 0 && f <= 1; };
  Progress progress(cb);
  EnvironmentModel m = run(s.cloud.xyz, {}, &progress);
  CHECK(m.point_count() > 1000);
  CHECK(m.point_count() < s.cloud.size());
  CHECK(m.normals.size() == 3 * m.point_count());
  CHECK(m.surfaces.size() >= std::size_t(s.steps + 1));
  REQUIRE(m.flights.size() == 1);
  CHECK(m.flights[0].step_count == s.steps);
  for (float h : m.flights[0].riser_heights) CHECK(std::abs(h - 0.16f) < 0.01f);
  const NavGraph& g = m.nav_graph;
  REQUIRE(g.node_count() > 0);
  std::vector<int> comp = components(g);
  CHECK(comp[nearest_node(g, -1.0f, 0.6f, 0)] ==
        comp[nearest_node(g, (s.steps - 1) * s.tread + 1.0f, 0.6f, s.steps * s.riser)]);
  CHECK_FALSE(m.obstacle_point_indices.empty());
  std::vector<std::string> stages;
  for (auto& [name, sec] : m.timings) {
    stages.push_back(name);
    CHECK(sec >= 0);
  }
  CHECK(stages == std::vector<std::string>{"downsample", "normals", "walk_surface", "stairs",
                                           "ramps", "nav_graph"});
}

TEST_CASE("bad input: empty, all NaN, too sparse, absurd options; no horizontal surface is empty") {
  CHECK_THROWS_WITH_AS(run({}), doctest::Contains("points"), ParameterError);
  std::vector<float> nan(300, std::numeric_limits<float>::quiet_NaN());
  CHECK_THROWS_WITH_AS(run(nan), doctest::Contains("no finite point"), ParameterError);
  std::vector<float> sparse = {0, 0, 0, 5, 5, 0, 9, 9, 0};
  CHECK_THROWS_WITH_AS(run(sparse), doctest::Contains("too sparse"), ParameterError);
  Stairs s = make_stairs(3);
  EnvironmentOptions o;
  o.downsample.voxel_size = -1;
  CHECK_THROWS_AS(run(s.cloud.xyz, o), ParameterError);
  o = {};
  o.nav_graph.cell_size = 50;
  CHECK_THROWS_WITH_AS(run(s.cloud.xyz, o), doctest::Contains("NavGraphOptions.cell_size"),
                       ParameterError);
  o = {};
  o.min_points = 0;
  CHECK_THROWS_WITH_AS(run(s.cloud.xyz, o), doctest::Contains("min_points"), ParameterError);
  // A single vertical wall: no horizontal surface -> the documented empty model.
  LabelledCloud wall;
  Sampler sm;
  sm.wall(wall, 0, 0, 4, 0, 0, 2.5f);
  EnvironmentModel m = run(wall.xyz);
  CHECK(m.surfaces.empty());
  CHECK(m.nav_graph.node_count() == 0);
  CHECK(m.nav_graph.indptr.size() == 1);
  CHECK(m.flights.empty());
  CHECK(m.ramps.empty());
}

TEST_CASE("a progress callback returning false cancels the pipeline") {
  Stairs s = make_stairs(3);
  Progress stop([](double, const std::string&) { return false; });
  CHECK_THROWS_AS(run(s.cloud.xyz, {}, &stop), Cancelled);
}
