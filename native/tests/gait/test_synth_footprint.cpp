// A7: subgoal and locomotion vector, footprint search on flat/sloped/bumpy ground and stairs.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "asiswalk/error.hpp"
#include "asiswalk/gait/footprint.hpp"

using namespace asiswalk;
using namespace asiswalk::gait;

namespace {
// Walk-surface points on a grid of `spacing` over [x0,x1] x [y0,y1] at height z(x, y).
template <class Z>
void grid(std::vector<float>& out, double x0, double x1, double y0, double y1, double spacing, Z z) {
  for (double x = x0; x <= x1 + 1e-9; x += spacing)
    for (double y = y0; y <= y1 + 1e-9; y += spacing) out.insert(out.end(), {float(x), float(y), float(z(x, y))});
}
}  // namespace

TEST_CASE("A7: subgoal is s_{k+2} of the passed point and v points from the pelvis to it") {
  std::vector<double> s{0, 0, 0.9, 0, 1, 0.9, 0, 2, 0.9, 1, 3, 1.0, 2, 3, 1.1};
  auto r = locomotion_target(s, Eigen::Vector3d(0.0, 1.2, 0.9));
  CHECK(r.passed_index == 1);
  CHECK(r.subgoal_index == 3);
  CHECK((r.subgoal - Eigen::Vector3d(1, 3, 1.0)).norm() < 1e-15);
  const Eigen::Vector3d d = Eigen::Vector3d(1, 1.8, 0.1);
  CHECK((r.direction - d.normalized()).norm() < 1e-12);
  CHECK((r.horizontal_direction - Eigen::Vector3d(1, 1.8, 0).normalized()).norm() < 1e-12);
  auto end = locomotion_target(s, Eigen::Vector3d(1.6, 3.0, 1.1), r.passed_index);
  CHECK(end.subgoal_index == 4);
  CHECK_FALSE(end.at_goal);
  auto goal = locomotion_target(s, Eigen::Vector3d(2.0, 3.0, 1.1), 3);
  CHECK(goal.at_goal);
  CHECK((goal.direction - Eigen::Vector3d(1, 0, 0.1).normalized()).norm() < 1e-12);
  CHECK_THROWS_AS(locomotion_target(std::vector<double>{0, 0, 0}, Eigen::Vector3d(0, 0, 0)), ParameterError);
  CHECK_THROWS_AS(locomotion_target(s, Eigen::Vector3d(0, 0, 0), 5), ParameterError);
}

TEST_CASE("A7 flat: footprint is the centroid of the walk surface in C_F at stride w") {
  std::vector<float> w;
  grid(w, -1.0, 1.0, -1.0, 2.0, 0.01, [](double, double) { return 0.0; });
  const Eigen::Vector3d heel(0.1, 0.0, 0.0), v(0, 1, 0.05);
  auto r = find_flat_footprint(w, heel, v, 0.7);
  REQUIRE(r.found);
  CHECK(r.cluster_count == 1);
  CHECK(r.points_in_search == r.cluster.size());
  CHECK((r.search_centre - Eigen::Vector3d(0.1, 0.7, 0.0)).norm() < 1e-12);
  CHECK(std::abs(r.footprint.x() - 0.1) < 1e-6);  // symmetric grid disc
  CHECK(std::abs(r.footprint.y() - 0.7) < 1e-6);
  CHECK(r.stride == doctest::Approx(0.7).epsilon(1e-6));
  // a disc of radius 0.08 on a 1 cm grid holds about pi 8^2 = 201 points
  CHECK(r.points_in_search > 190);
  CHECK(r.points_in_search < 215);
}

TEST_CASE("A7 sloped: the footprint lies on the slope") {
  std::vector<float> w;
  const double g = std::tan(6.0 * 3.14159265358979 / 180.0);
  grid(w, -0.5, 0.5, -0.5, 2.0, 0.01, [&](double, double y) { return g * y; });
  auto r = find_flat_footprint(w, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), 0.65);
  REQUIRE(r.found);
  CHECK(r.footprint.z() == doctest::Approx(g * r.footprint.y()).epsilon(1e-5));
  CHECK(r.footprint.y() == doctest::Approx(0.65).epsilon(1e-5));
}

TEST_CASE("A7 bumpy: the largest walkable cluster wins over a smaller one") {
  // floor with a 3.5 cm gap (a drain) crossing C_F (centre y = 0.70) at y = 0.64..0.675:
  // two clusters, the larger one ahead of the gap
  std::vector<float> w;
  grid(w, -0.3, 0.3, 0.0, 0.645, 0.01, [](double, double) { return 0.0; });
  grid(w, -0.3, 0.3, 0.675, 1.2, 0.01, [](double, double) { return 0.0; });
  auto r = find_flat_footprint(w, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), 0.70);
  REQUIRE(r.found);
  CHECK(r.cluster_count == 2);
  CHECK(r.footprint.y() > 0.675);  // centroid of the far part
  for (auto i : r.cluster) CHECK(w[3 * i + 1] > 0.67f);
  CHECK(r.cluster.size() > r.points_in_search / 2);
  // a point cloud outside the height band is ignored; nothing inside -> not found
  std::vector<float> high;
  grid(high, -0.3, 0.3, 0.0, 1.2, 0.02, [](double, double) { return 0.6; });
  auto none = find_flat_footprint(high, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), 0.7);
  CHECK_FALSE(none.found);
  CHECK(none.points_in_search == 0);
}

TEST_CASE("A7 flat search rejects bad input") {
  std::vector<float> w{0, 0, 0};
  CHECK_THROWS_AS(find_flat_footprint(w, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 0.7), ParameterError);
  CHECK_THROWS_AS(find_flat_footprint(w, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0, 1, 0), 0.7), ParameterError);
  CHECK_THROWS_AS(find_flat_footprint(w, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), -0.1), ParameterError);
  FootprintSearchOptions o;
  o.link_distance = 0;
  CHECK_THROWS_AS(find_flat_footprint(w, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), 0.7, o), ParameterError);
}

TEST_CASE("A7 stairs: 3/4 of the foot on the tread, ascending and descending") {
  StairFootprintOptions o;  // L_f = 0.26
  // ascending: nosing of the next tread at y = 0.3, z = 0.17, tread extends to +y
  auto up = find_stair_footprint(Eigen::Vector3d(0.1, 0.0, 0.0), Eigen::Vector3d(0, 1, 0), 0.3,
                                 Eigen::Vector3d(5.0, 0.3, 0.17), Eigen::Vector3d(0, 1, 0), o);
  REQUIRE(up.found);
  CHECK(up.ascending);
  CHECK(up.heel.y() == doctest::Approx(0.3 - 0.26 / 4).epsilon(1e-12));
  CHECK(up.toe.y() == doctest::Approx(0.3 + 0.75 * 0.26).epsilon(1e-12));
  CHECK(up.heel.x() == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(up.heel.z() == 0.17);
  CHECK(up.on_tread_length == doctest::Approx(0.75 * 0.26).epsilon(1e-12));
  CHECK(up.stride == doctest::Approx(0.3 - 0.065).epsilon(1e-12));
  // descending: walking +y off the lower tread whose nosing is at y = 0.5; the tread lies behind
  auto down = find_stair_footprint(Eigen::Vector3d(0, 0, 0.34), Eigen::Vector3d(0, 1, 0), 0.4,
                                   Eigen::Vector3d(0, 0.5, 0.17), Eigen::Vector3d(0, -1, 0), o);
  REQUIRE(down.found);
  CHECK_FALSE(down.ascending);
  CHECK(down.toe.y() == doctest::Approx(0.5 + 0.26 / 4).epsilon(1e-12));
  CHECK(down.heel.y() == doctest::Approx(0.5 - 0.75 * 0.26).epsilon(1e-12));
  CHECK(down.on_tread_length == doctest::Approx(0.75 * 0.26).epsilon(1e-12));
  // oblique approach (30 deg): still 3/4 of the foot's length on the tread side
  const Eigen::Vector3d v(std::sin(0.5236), std::cos(0.5236), 0);
  auto ob = find_stair_footprint(Eigen::Vector3d(0, 0, 0), v, 0.3, Eigen::Vector3d(0, 0.3, 0.17),
                                 Eigen::Vector3d(0, 1, 0), o);
  REQUIRE(ob.found);
  CHECK(ob.on_tread_length == doctest::Approx(0.195).epsilon(1e-9));
  // walking along the nosing: not found
  auto along = find_stair_footprint(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), 0.3,
                                    Eigen::Vector3d(0, 0.3, 0.17), Eigen::Vector3d(0, 1, 0), o);
  CHECK_FALSE(along.found);
  o.on_tread_fraction = 1.5;
  CHECK_THROWS_AS(find_stair_footprint(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), 0.3,
                                       Eigen::Vector3d(0, 0.3, 0.17), Eigen::Vector3d(0, 1, 0), o),
                  ParameterError);
}
