#include <doctest/doctest.h>

#include <cmath>

#include "asiswalk/env/ramps.hpp"
#include "asiswalk/error.hpp"
#include "env/synthetic.hpp"

using namespace asiswalk;
using namespace asiswalk::env;
using namespace asiswalk::test;

TEST_CASE("3 and 6 degree ramps: angle within 0.5 deg, rise, run, width, landings") {
  for (float angle : {3.0f, 6.0f}) {
    CAPTURE(angle);
    RampScene r = make_ramp(angle, 4.0f, 1.5f);
    // Separate labels, and merged with the landings (region growing may do either).
    for (bool merged : {false, true}) {
      CAPTURE(merged);
      LabelledCloud c = r.cloud;
      if (merged)
        for (auto& l : c.label)
          if (l > 0) l = 0;
      RampsResult res = detect_ramps(c.xyz.data(), c.size(), c.label.data(), c.surfaces);
      REQUIRE(res.ramps.size() == 1);
      const auto& m = res.ramps[0];
      CHECK(std::abs(m.angle_deg - angle) < 0.5f);
      CHECK(std::abs(m.rise - r.rise) < 0.02f);
      CHECK(std::abs(m.run - r.run) < 0.15f);
      CHECK(std::abs(m.width - r.width) < 0.05f);
      CHECK(m.direction[0] == doctest::Approx(1.0f).epsilon(0.01));
      CHECK(m.lower_landing == 0);
      CHECK(m.upper_landing == (merged ? 0 : 2));
      CHECK(std::abs(m.foot[0] - 0.0f) < 0.15f);
      CHECK(std::abs(m.head[0] - r.run) < 0.15f);
    }
  }
}

TEST_CASE("level floors give no ramp; options are checked") {
  Stairs s = make_stairs(6);
  CHECK(detect_ramps(s.cloud.xyz.data(), s.cloud.size(), s.cloud.label.data(), s.cloud.surfaces)
            .ramps.empty());
  RampOptions o;
  o.cell_size = -1;
  CHECK_THROWS_WITH_AS(detect_ramps(nullptr, 0, nullptr, 0, o),
                       doctest::Contains("RampOptions.cell_size"), ParameterError);
  std::vector<float> p = {0, 0, 0};
  std::vector<std::int32_t> l = {4};
  CHECK_THROWS_AS(detect_ramps(p.data(), 1, l.data(), 2), ParameterError);
}
