// BVH reader/writer and FK: synthetic files with known geometry, every real clip
// in ../shared/data/mocap, and the malformed-input errors.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>

#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/bvh_writer.hpp"
#include "asiswalk/body/forward_kinematics.hpp"
#include "asiswalk/error.hpp"
#include "test_support.hpp"

using namespace asiswalk;
using namespace asiswalk::body;

namespace {

// A two-bone arm, Y up, cm: root at (0, 100, 0), elbow 30 cm up (+Y), End Site 20 cm along +X.
const char* kArm =
    "HIERARCHY\n"
    "ROOT Root\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Elbow\n  {\n    OFFSET 0 30 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 20 0 0\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.01\n"
    "0 100 0 0 0 0 0 0 0\n"
    "10 100 0 90 0 0 0 0 90\n";

Motion parse(const std::string& s, BvhReadOptions o = {}) { return parse_bvh(s.data(), s.size(), "test.bvh", o); }

std::string expect_error(const std::string& text, std::int64_t* line = nullptr) {
  try {
    BvhReadOptions o;
    o.units = "cm";
    parse(text, o);
  } catch (const FormatError& e) {
    CHECK(e.kind() == FileKind::Motion);
    CHECK(e.path() == "test.bvh");
    if (line) *line = e.line();
    return e.problem();
  }
  FAIL("no FormatError");
  return "";
}

}  // namespace

TEST_CASE("bvh: known two-bone geometry, Y-up cm converted to Z-up metres") {
  BvhReadOptions o;
  o.units = "cm";
  o.up_axis = "y";
  Motion m = parse(kArm, o);
  REQUIRE(m.names.size() == 3);
  CHECK(m.names[2] == "Elbow_end");
  CHECK(m.is_end_site[2] == 1);
  CHECK(m.parents[1] == 0);
  CHECK(m.frames == 2);
  CHECK(m.frame_time == doctest::Approx(0.01));
  FkResult fk = forward_kinematics(m);
  auto at = [&](int f, int j, int k) { return fk.positions[(f * 3 + j) * 3 + k]; };
  // Frame 0: Y up -> Z up: root at z = 1 m; elbow at z = 1.3; tip 0.2 m along +X.
  CHECK(at(0, 0, 2) == doctest::Approx(1.0));
  CHECK(at(0, 1, 2) == doctest::Approx(1.3));
  CHECK(at(0, 2, 0) == doctest::Approx(0.2));
  CHECK(at(0, 2, 2) == doctest::Approx(1.3));
  // Frame 1: root moved 10 cm in X and turned 90 deg about the file's Z (our -Y):
  // the file's +Y (up) becomes the file's -X, so the elbow is 0.3 m to -X of the root.
  CHECK(at(1, 0, 0) == doctest::Approx(0.1));
  CHECK(at(1, 1, 0) == doctest::Approx(0.1 - 0.3));
  CHECK(at(1, 1, 2) == doctest::Approx(1.0));
  // Elbow turned 90 about the file's Y: the file's +X tip goes to the file's -Z ... then root's turn.
  // File-frame tip: R_z(90) [elbow + R_y(90)(20,0,0)] = R_z(90)(0,30,-20)... = (-30, 0, -20) + root.
  CHECK(at(1, 2, 0) == doctest::Approx(0.1 - 0.3));
  CHECK(at(1, 2, 1) == doctest::Approx(0.2));  // file z = -0.2 -> our y = +0.2
  CHECK(at(1, 2, 2) == doctest::Approx(1.0));
}

TEST_CASE("bvh: unit and up-axis guesses") {
  Motion m = parse(kArm);
  CHECK(m.up_axis == 'y');  // taller along the file's Y (30) than along Z (0)
  // 30 units tall; the candidate nearest 0.9 * 1.70 m = 1.53 m is CMU (1.69 m), not inch (0.76 m).
  CHECK(m.metres_per_unit == doctest::Approx(0.056444));
  BvhReadOptions s;
  s.stature_hint_m = 0.9;  // a child-sized hint: 0.81 m -> inch (0.76 m)
  CHECK(parse(kArm, s).metres_per_unit == doctest::Approx(0.0254));
  BvhReadOptions o;
  o.metres_per_unit = 0.05;
  CHECK(parse(kArm, o).metres_per_unit == doctest::Approx(0.05));
}

TEST_CASE("bvh: writer round trip keeps FK positions") {
  BvhReadOptions o;
  o.units = "cm";
  Motion m = parse(kArm, o);
  for (const char* order : {"ZXY", "XYZ", "YZX", "ZYX"}) {
    BvhWriteOptions w;
    w.rotation_order = order;
    std::string text = format_bvh(m, w);
    Motion back = parse(text, o);
    FkResult a = forward_kinematics(m), b = forward_kinematics(back);
    REQUIRE(a.positions.size() == b.positions.size());
    for (std::size_t i = 0; i < a.positions.size(); ++i) CHECK(a.positions[i] == doctest::Approx(b.positions[i]).epsilon(1e-5));
  }
}

TEST_CASE("bvh: euler decomposition unwraps to the previous frame") {
  double prev[3] = {3.0, 0.1, -3.0};
  double q[4];
  // R = Rz(3.2) Rx(0.1) Ry(-3.2): angles beyond pi must come back as given when near prev.
  Eigen::Quaterniond r = Eigen::AngleAxisd(3.2, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()) *
                         Eigen::AngleAxisd(-3.2, Eigen::Vector3d::UnitY());
  q[0] = r.w(), q[1] = r.x(), q[2] = r.y(), q[3] = r.z();
  double e[3];
  euler_from_quaternion(q, "ZXY", prev, e);
  CHECK(e[0] == doctest::Approx(3.2));
  CHECK(e[1] == doctest::Approx(0.1));
  CHECK(e[2] == doctest::Approx(-3.2));
}

TEST_CASE("bvh: malformed input names file, line and problem") {
  std::string good = kArm;
  std::int64_t line = 0;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  CHECK(expect_error("", &line).find("empty") != std::string::npos);
  CHECK(expect_error(replace("HIERARCHY", "HIERARCHX"), &line).find("HIERARCHY") != std::string::npos);
  CHECK(line == 1);
  // Malformed hierarchy: a missing closing brace.
  CHECK(expect_error(replace("    }\n  }\n}\n", "    }\n  }\n"), &line).find("missing '}'") != std::string::npos);
  CHECK(line == 15);
  CHECK(expect_error(replace("CHANNELS 3 Zrotation", "CHANNELS 3 Qrotation"), &line).find("unknown channel") != std::string::npos);
  CHECK(line == 9);
  CHECK(expect_error(replace("CHANNELS 3", "CHANNELS 9"), &line).find("channel count") != std::string::npos);
  // Channel count vs motion line.
  CHECK(expect_error(replace("0 100 0 0 0 0 0 0 0\n", "0 100 0 0 0 0 0 0\n"), &line).find("has 8 values, the channels need 9") !=
        std::string::npos);
  CHECK(line == 19);
  CHECK(expect_error(replace("0 100 0 0 0 0 0 0 0\n", "0 100 0 0 0 0 0 0 0 1\n"), &line).find("more than") != std::string::npos);
  // Non-numeric values.
  CHECK(expect_error(replace("10 100 0 90", "10 1oo 0 90"), &line).find("non-numeric value '1oo'") != std::string::npos);
  CHECK(line == 20);
  CHECK(expect_error(replace("10 100 0 90", "10 nan 0 90"), &line).find("non-numeric") != std::string::npos);
  // Zero frames, missing frames, extra lines.
  CHECK(expect_error(replace("Frames: 2", "Frames: 0"), &line).find("zero frames") != std::string::npos);
  CHECK(line == 17);
  CHECK(expect_error(replace("Frames: 2", "Frames: 3"), &line).find("ends after 2 of 3") != std::string::npos);
  CHECK(expect_error(replace("Frames: 2", "Frames: 1"), &line).find("more frame lines") != std::string::npos);
  CHECK(expect_error(replace("Frames: 2", "Frames: many")).find("not an integer") != std::string::npos);
  // Absurd frame times.
  CHECK(expect_error(replace("Frame Time: 0.01", "Frame Time: 0"), &line).find("absurd frame time") != std::string::npos);
  CHECK(line == 18);
  CHECK(expect_error(replace("Frame Time: 0.01", "Frame Time: 3600")).find("absurd frame time") != std::string::npos);
  CHECK(expect_error(replace("Frame Time: 0.01", "Frame Time: -0.01")).find("absurd frame time") != std::string::npos);
  CHECK(expect_error(replace("OFFSET 0 30 0", "OFFSET 0 x 0")).find("expected a number for OFFSET") != std::string::npos);
  CHECK(expect_error(replace("End Site", "End Sight")).find("End Site") != std::string::npos);
  CHECK(expect_error(good.substr(0, good.find("MOTION"))).find("unexpected end of file") != std::string::npos);
  CHECK_THROWS_AS(read_bvh("/nonexistent/x.bvh"), FileError);
  BvhReadOptions bad;
  bad.units = "furlong";
  CHECK_THROWS_AS(parse(kArm, bad), ParameterError);
}

TEST_CASE("bvh: every real clip parses with the right units, axes and frame count") {
  auto dir = test::shared_data_dir();
  if (dir.empty()) {
    MESSAGE("../shared/data absent: skipped");
    return;
  }
  struct Case {
    const char* file;
    std::int64_t frames, joints;
    double frame_time, unit;
    char up;
  } cases[] = {
      {"cmu_131_01.bvh", 994, 38, 1.0 / 120, 0.056444, 'y'},
      {"cmu_114_13_walk.bvh", 311, 38, 1.0 / 120, 0.056444, 'y'},
      // Z-up rig inside, but its root turns -90 about X: the world is Y up.
      {"cmu_007_01_ccbase_rig.bvh", 157, 142, 1.0 / 60, 0.01, 'y'},
      {"dataset-2_walk_normal_001.bvh", 273, 27, 1.0 / 30, 0.01, 'y'},
      {"dataset-2_walk_elderly_001.bvh", 414, 27, 1.0 / 30, 0.01, 'y'},
      {"dataset-1_walk_childish_001.bvh", 235, 27, 1.0 / 30, 0.01, 'y'},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    Motion m = read_bvh((dir / "mocap" / c.file).string());
    CHECK(m.frames == c.frames);
    CHECK(static_cast<std::int64_t>(m.names.size()) == c.joints);
    CHECK(m.frame_time == doctest::Approx(c.frame_time).epsilon(1e-3));
    CHECK(m.metres_per_unit == doctest::Approx(c.unit));
    CHECK(m.up_axis == c.up);
    FkResult fk = forward_kinematics(m);
    // The figure stands on the floor with Z up: the highest joint is 1.2-2.0 m above the lowest.
    float lo = 1e9f, hi = -1e9f;
    for (std::int64_t j = 0; j < fk.joints; ++j) {
      lo = std::min(lo, fk.positions[j * 3 + 2]);
      hi = std::max(hi, fk.positions[j * 3 + 2]);
    }
    CHECK(hi - lo > 1.2f);
    CHECK(hi - lo < 2.0f);
  }
}
