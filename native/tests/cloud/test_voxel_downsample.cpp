#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "asiswalk/cloud/voxel_downsample.hpp"
#include "asiswalk/error.hpp"

using namespace asiswalk;
using namespace asiswalk::cloud;

TEST_CASE("voxel centroids: one per occupied cell, sorted keys, counts add up") {
  // Points at 1 cm spacing on a 0.3 x 0.3 m square at z = 0.5, off the cell boundaries
  // (the grid starts at the cloud's lower corner, fixed by an anchor point at the origin):
  // 3 cm cells hold 3x3 points, the first one also the anchor.
  std::vector<float> pts{0.0f, 0.0f, 0.5f};
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) pts.insert(pts.end(), {0.004f + 0.01f * i, 0.004f + 0.01f * j, 0.5f});
  VoxelDownsampleOptions o;
  o.voxel_size = 0.03;
  auto r = voxel_downsample(pts.data(), pts.size() / 3, o);
  REQUIRE(r.point_count() == 100);
  int total = 0;
  for (auto c : r.count) {
    total += c;
    CHECK(c == (total == 10 ? 10 : 9));
  }
  CHECK(total == 901);
  // Sorted x-major: first centroid is the lowest cell's (9 points around 0.014, + anchor).
  CHECK(r.positions[0] == doctest::Approx(0.126 / 10).epsilon(1e-4));
  CHECK(r.positions[1] == doctest::Approx(0.126 / 10).epsilon(1e-4));
  CHECK(r.positions[3] == doctest::Approx(0.014).epsilon(1e-4));
  CHECK(r.positions[4] == doctest::Approx(0.044).epsilon(1e-4));
  CHECK(r.positions[2] == doctest::Approx(0.5));
  for (std::size_t j = 1; j < r.point_count(); ++j) {
    bool ordered = r.positions[3 * j] > r.positions[3 * (j - 1)] + 1e-4f ||
                   (std::fabs(r.positions[3 * j] - r.positions[3 * (j - 1)]) < 1e-4f &&
                    r.positions[3 * j + 1] > r.positions[3 * (j - 1) + 1]);
    CHECK(ordered);
  }
}

TEST_CASE("bit-identical whatever the thread count; attribute of the first point") {
  std::vector<float> pts;
  std::vector<std::int32_t> attr;
  unsigned s = 12345;
  for (int i = 0; i < 200000; ++i) {
    for (int k = 0; k < 3; ++k) {
      s = s * 1664525u + 1013904223u;
      pts.push_back((s >> 8) / float(1 << 24) * 2.0f);
    }
    attr.push_back(i % 7);
  }
  VoxelDownsampleOptions o;
  o.voxel_size = 0.05;
  o.threads = 1;
  auto a = voxel_downsample(pts.data(), attr.size(), o, attr.data());
  o.threads = 2;
  auto b = voxel_downsample(pts.data(), attr.size(), o, attr.data());
  o.threads = 3;
  auto c = voxel_downsample(pts.data(), attr.size(), o, attr.data());
  CHECK(a.positions == b.positions);
  CHECK(a.positions == c.positions);
  CHECK(a.count == c.count);
  CHECK(a.attribute == c.attribute);
  CHECK(a.point_count() > 50000);
}

TEST_CASE("bad input: voxel size, NaN points, empty") {
  std::vector<float> pts{0, 0, 0, 1, 1, 1};
  VoxelDownsampleOptions o;
  o.voxel_size = 0;
  CHECK_THROWS_AS(voxel_downsample(pts.data(), 2, o), ParameterError);
  o.voxel_size = -1;
  CHECK_THROWS_AS(voxel_downsample(pts.data(), 2, o), ParameterError);
  o.voxel_size = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(voxel_downsample(pts.data(), 2, o), ParameterError);
  o.voxel_size = 1e-7;  // 1 m / 1e-7 m > 2^21 cells
  CHECK_THROWS_AS(voxel_downsample(pts.data(), 2, o), ParameterError);
  o.voxel_size = 0.03;
  CHECK(voxel_downsample(pts.data(), 0, o).point_count() == 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> bad{nan, 0, 0, 0, nan, 0};
  auto r = voxel_downsample(bad.data(), 2, o);
  CHECK(r.point_count() == 0);
  CHECK(r.dropped_nonfinite == 2);
  std::vector<float> mixed{nan, 0, 0, 0.5f, 0.5f, 0.5f};
  r = voxel_downsample(mixed.data(), 2, o);
  CHECK(r.point_count() == 1);
  CHECK(r.dropped_nonfinite == 1);
}
