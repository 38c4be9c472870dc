#pragma once
// Terrestrial laser-scanner simulator for tests and benchmarks (issue 3 item 8):
// rays on fixed angular steps from each station (so density falls with range, as with a
// real scanner), cast against a scene of oriented boxes (floors, walls, bins, thresholds,
// ramps = tilted slabs, stair steps, furniture), first hit only (occlusion), Gaussian range
// noise and a small angular jitter (never a perfect grid), a maximum range.
// Deterministic: every ray's noise comes from a counter-based generator keyed by
// (seed, station, row, column), so the output does not depend on the thread count.
#include <cstdint>
#include <vector>

#include "asiswalk/progress.hpp"

namespace asiswalk::sim {

// A box of half extents `half` along its own axes, centred at `center`; `axes` is the
// row-major 3x3 rotation whose COLUMNS are the box's local x, y, z axes in world frame
// (identity = axis-aligned). A ramp is a slab rotated about a horizontal axis.
struct OrientedBox {
  float center[3] = {0, 0, 0};
  float half[3] = {0.5f, 0.5f, 0.5f};  // metres, > 0
  float axes[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
};

// Read-only views of the caller's arrays: B boxes as (B,3) centres, (B,3) half extents,
// (B,9) row-major rotations; S stations as (S,3) positions. Metres, Z up.
struct SceneView {
  const float* box_center = nullptr;
  const float* box_half = nullptr;
  const float* box_axes = nullptr;  // nullptr: all boxes axis-aligned
  std::size_t box_count = 0;
};

struct ScanOptions {
  double horizontal_step_deg = 0.2;   // azimuth step, degrees, (0.005, 10]
  double vertical_step_deg = 0.2;     // elevation step, degrees, (0.005, 10]
  double min_elevation_deg = -89.0;   // lowest ray, degrees, [-90, max_elevation_deg)
  double max_elevation_deg = 89.0;    // highest ray, degrees, (min_elevation_deg, 90]
  double min_range = 0.3;             // metres: nearer hits are dropped (scanner body), >= 0
  double max_range = 40.0;            // metres: farther or no hit -> no point, > min_range
  double range_noise_sigma = 0.0025;  // metres, standard deviation of range noise, [0, 0.1]
  double angular_jitter = 0.1;        // fraction of a step, uniform +-, [0, 0.5]
  std::uint64_t seed = 1;             // noise seed
  int threads = 0;                    // worker threads, 0 = all cores
};

struct ScanResult {
  std::vector<float> positions;        // N x 3, metres
  std::vector<std::int32_t> station;   // N, index of the station that saw the point
  std::size_t rays_cast = 0;           // rays over all stations (hits + misses)
  std::size_t point_count() const { return station.size(); }
};

// Throws ParameterError for bad options, empty scene, boxes with half <= 0 or NaN, or a
// rotation that is not orthonormal.
ScanResult simulate_scan(const SceneView& scene, const float* stations, std::size_t station_count,
                         const ScanOptions& options = {}, Progress* progress = nullptr);

// Convenience for C++ callers (benchmarks, tests).
ScanResult simulate_scan(const std::vector<OrientedBox>& boxes,
                         const std::vector<float>& stations,  // S x 3
                         const ScanOptions& options = {}, Progress* progress = nullptr);

// Builders for scene primitives.
OrientedBox axis_box(float xmin, float ymin, float zmin, float xmax, float ymax, float zmax);
// A slab of `thickness` whose top face rises from (x0, y, z0) at the foot to (x1, y, z1),
// spanning y in [ymin, ymax]; used for ramps (x0 < x1).
OrientedBox ramp_slab_x(float x0, float z0, float x1, float z1, float ymin, float ymax,
                        float thickness);

}  // namespace asiswalk::sim
