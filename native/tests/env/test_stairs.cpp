#include <doctest/doctest.h>

#include <cmath>

#include "asiswalk/env/stair_flights.hpp"
#include "asiswalk/error.hpp"
#include "env/synthetic.hpp"

using namespace asiswalk;
using namespace asiswalk::env;
using namespace asiswalk::test;

namespace {
// Tread points within `margin` of a tread edge lose their label, as PCA normals tilt there.
void erode_labels(Stairs& s, float margin) {
  auto& c = s.cloud;
  for (std::size_t i = 0; i < c.size(); ++i) {
    int n = c.label[i];
    if (n <= 0) continue;
    float x = c.xyz[3 * i], y = c.xyz[3 * i + 1];
    float x0 = (n - 1) * s.tread, x1 = n < s.steps ? n * s.tread : 1e9f;
    if (x < x0 + margin || x > x1 - margin || y < margin || y > s.width - margin) c.label[i] = -1;
  }
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.label[i] == 0 && c.xyz[3 * i] > -margin) c.label[i] = -1;
}
}  // namespace

TEST_CASE("a straight flight: every step, risers and treads within 1 cm, width, nosings") {
  for (auto [steps, riser, tread] : {std::tuple{10, 0.17f, 0.28f}, std::tuple{8, 0.15f, 0.30f},
                                     std::tuple{12, 0.18f, 0.26f}}) {
    CAPTURE(steps);
    Stairs s = make_stairs(steps, riser, tread, 1.1f);
    erode_labels(s, 0.03f);
    StairFlightsResult r =
        detect_stair_flights(s.cloud.xyz.data(), s.cloud.size(), s.cloud.label.data(),
                             s.cloud.surfaces);
    REQUIRE(r.flights.size() == 1);
    const StairFlight& f = r.flights[0];
    CHECK(f.tread_surfaces.size() == std::size_t(steps - 1));
    CHECK(f.lower_landing == 0);
    CHECK(f.upper_landing == steps);
    REQUIRE(f.step_count == steps);
    for (float h : f.riser_heights) CHECK(std::abs(h - riser) < 0.01f);
    REQUIRE(f.tread_depths.size() == std::size_t(steps - 1));
    for (float d : f.tread_depths) CHECK(std::abs(d - tread) < 0.01f);
    CHECK(std::abs(f.width - 1.1f) < 0.05f);
    CHECK(f.direction[0] == doctest::Approx(1.0f).epsilon(0.01));
    CHECK(std::abs(f.rise - steps * riser) < 0.02f);
    REQUIRE(f.nosings.size() == 6u * steps);
    for (int n = 0; n < steps; ++n) {
      const float* e = &f.nosings[6 * n];
      CHECK(std::abs(e[0] - n * tread) < 0.01f);
      CHECK(std::abs(e[3] - n * tread) < 0.01f);
      CHECK(std::abs(e[2] - (n + 1) * riser) < 0.01f);
      CHECK(std::abs(std::abs(e[4] - e[1]) - 1.1f) < 0.05f);
    }
    for (int n = 1; n < steps; ++n) CHECK(r.surface_is_tread[n] == 1);
    CHECK(r.surface_is_tread[0] == 0);
    CHECK(r.surface_is_tread[steps] == 0);
  }
}

TEST_CASE("level floors and a ramp are not stairs; options are checked") {
  RampScene ramp = make_ramp(6.0f);
  auto r = detect_stair_flights(ramp.cloud.xyz.data(), ramp.cloud.size(), ramp.cloud.label.data(),
                                ramp.cloud.surfaces);
  CHECK(r.flights.empty());
  CHECK(detect_stair_flights(nullptr, 0, nullptr, 0).flights.empty());
  StairFlightOptions o;
  o.min_riser = 0.3f;
  CHECK_THROWS_WITH_AS(detect_stair_flights(nullptr, 0, nullptr, 0, o),
                       doctest::Contains("StairFlightOptions.min_riser"), ParameterError);
  o = {};
  o.boundary.iterations = 0;
  CHECK_THROWS_WITH_AS(detect_stair_flights(nullptr, 0, nullptr, 0, o),
                       doctest::Contains("iterations"), ParameterError);
}

TEST_CASE("risers above max_riser break the flight") {
  Stairs s = make_stairs(6, 0.17f, 0.28f, 1.0f);
  StairFlightOptions o;
  o.max_riser = 0.15f;
  auto r = detect_stair_flights(s.cloud.xyz.data(), s.cloud.size(), s.cloud.label.data(),
                                s.cloud.surfaces, o);
  CHECK(r.flights.empty());
}
