#pragma once
// A point cloud as the rest of the pipeline sees it: local float32 positions
// plus the double-precision origin that recovers world coordinates.
//
// World coordinates (georeferenced scans are ~1e5-1e6 m) do not fit float32
// to the millimetre, so readers shift every point by `origin` in double before
// storing it; world = positions + origin.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace asiswalk::cloud {

struct PointCloud {
  std::vector<float> positions;             // N by 3, row-major, local metres (world - origin)
  std::array<double, 3> origin{0, 0, 0};    // world metres
  std::vector<float> normals;               // N by 3, or empty
  std::vector<std::uint8_t> colors;         // N by 3 (r, g, b) 0-255, or empty
  std::vector<float> intensity;             // N, as stored in the file, or empty
  std::vector<std::uint8_t> classification; // N (ASPRS classes), or empty
  std::vector<double> viewpoints;           // S by 3 scanner positions, world metres
  std::string units = "m";                  // unit the input was in: "m", "ft", "us-ft", "mixed"
  std::vector<std::string> source_units;    // per source file
  std::int64_t dropped_nonfinite = 0;       // points with a NaN/inf coordinate, not kept
  std::vector<std::string> sources;         // the files merged, in order

  std::size_t size() const { return positions.size() / 3; }
  bool empty() const { return positions.empty(); }
};

}  // namespace asiswalk::cloud
