#pragma once
// Ramps: parts of walk surfaces whose plane slopes more than `min_slope_deg`.
// A local plane is fitted around each cell of a surface's plan grid, so a ramp is
// found whether region growing kept it apart from its landings or merged them; the
// angle comes from one plane through the ramp's interior (away from the kinks), the
// rise from the landings' heights, the run from rise / tan(angle), the clear width
// from the wall points beside the ramp's middle (else the walk points' extent).
#include <cstdint>
#include <vector>

#include "asiswalk/progress.hpp"

namespace asiswalk::env {

struct RampOptions {
  float min_slope_deg = 2.0f;    // degrees, steeper than this is a ramp; [0.1, 30]
  float max_slope_deg = 20.0f;   // degrees, steeper is not walkable; (min_slope_deg, 45]
  float cell_size = 0.1f;        // m, cell of the local-slope grid; [0.01, 2]
  float window = 0.25f;          // m, half-size of the local plane window; [cell_size, 5]
  float min_area = 0.5f;         // m², smaller sloped patches are not ramps; >= 0
  float landing_search = 0.6f;   // m beyond each end searched for a landing; (0.05, 10]
  float wall_band_min = 0.1f;    // m above the ramp where wall points start; [0, wall_band_max)
  float wall_band_max = 1.2f;    // m above the ramp where they end; (wall_band_min, 5]
};

struct Ramp {
  std::int32_t surface = -1;          // walk surface the ramp lies on
  float angle_deg = 0;                // slope of the fitted plane
  float rise = 0, run = 0, length = 0;  // m: height gained, horizontal run, along the slope
  float width = 0;                    // m, clear width (wall to wall where walls are seen)
  float direction[3] = {1, 0, 0};     // unit, horizontal, uphill
  float foot[3] = {0, 0, 0};          // m, centre of the bottom edge (kink with the landing)
  float head[3] = {0, 0, 0};          // m, centre of the top edge
  std::int32_t lower_landing = -1;    // surface of the level landing below, -1 if none
  std::int32_t upper_landing = -1;    // above
  float lower_landing_z = 0, upper_landing_z = 0;  // m, landing heights (when found)
  std::vector<std::int32_t> points;   // indices into Q of the ramp's points, ascending
};

struct RampsResult {
  std::vector<Ramp> ramps;  // ordered by surface, then by position in the grid
};

RampsResult detect_ramps(const float* points, std::size_t count,
                         const std::int32_t* point_surface, std::int32_t surface_count,
                         const RampOptions& options = {}, Progress* progress = nullptr);

void validate(const RampOptions& options);

}  // namespace asiswalk::env
