// Gait analysis in C++: a real clip (skipped without ../shared/data) and the
// no-gait-cycle error on a clip that stands still.
#include <doctest/doctest.h>

#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/retarget.hpp"
#include "asiswalk/error.hpp"
#include "asiswalk/gait/gait_analysis.hpp"
#include "test_support.hpp"

using namespace asiswalk;

TEST_CASE("gait: standing still has no gait cycle") {
  body::Dhm dhm = body::dhm_from_stature(1.7);
  std::vector<double> dofs(200 * body::kDhmDofCount, 0.0);
  for (int f = 0; f < 200; ++f) dofs[static_cast<std::size_t>(f) * body::kDhmDofCount + 2] = dhm.pelvis_height;
  try {
    gait::analyse_gait(dhm, dofs.data(), 200, 0.01, "still.bvh");
    FAIL("no error");
  } catch (const FormatError& e) {
    CHECK(e.kind() == FileKind::Motion);
    CHECK(e.path() == "still.bvh");
    CHECK(e.problem().find("no detectable gait cycle") != std::string::npos);
  }
  gait::GaitAnalysisOptions bad;
  bad.phase_samples = 1;
  CHECK_THROWS_AS(gait::analyse_gait(dhm, dofs.data(), 200, 0.01, "still.bvh", bad), ParameterError);
}

TEST_CASE("gait: Bandai-Namco normal walk, 33-frame strides at 30 fps") {
  auto dir = test::shared_data_dir();
  if (dir.empty()) {
    MESSAGE("../shared/data absent: skipped");
    return;
  }
  body::Motion m = body::read_bvh((dir / "mocap" / "dataset-2_walk_normal_001.bvh").string());
  body::RetargetResult r = body::retarget(m);
  gait::GaitAnalysisResult g = gait::analyse_gait(r.body, r.dofs.data(), r.frames, r.frame_time, m.source);
  REQUIRE(g.heel_strikes[0].size() >= 5);
  for (std::size_t i = 1; i < g.heel_strikes[0].size(); ++i)
    CHECK(std::abs(g.heel_strikes[0][i] - g.heel_strikes[0][i - 1] - 33) <= 1);
  CHECK(g.stride_time == doctest::Approx(1.1).epsilon(0.05));
  CHECK(g.cadence == doctest::Approx(108).epsilon(0.05));
  REQUIRE(g.reference_step >= 0);
  const gait::GaitStep& s = g.steps[static_cast<std::size_t>(g.reference_step)];
  CHECK(s.stance_angles.size() == 101 * 7);
  CHECK(s.initial_posture.size() == 41);
}
