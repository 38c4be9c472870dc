#pragma once
// Stair flights m from the walk surfaces: level, tread-sized surfaces W_{m,n}
// chained bottom to top (riser within limits, tread depth within limits, the next
// tread overlapping in plan along the same direction), each with its tread boundary
// B_{m,n} (method §3.4, env/tread_boundary.hpp), and the flight's dimensions: riser
// heights, tread depths (nosing to nosing), width, nosing lines, direction, steps.
// The landings at each end are found where a level surface lies one riser below
// the first tread's nosing / above the last tread's back edge.
#include <cstdint>
#include <vector>

#include "asiswalk/env/tread_boundary.hpp"
#include "asiswalk/progress.hpp"

namespace asiswalk::env {

struct StairFlightOptions {
  float max_tread_slope_deg = 3.0f;  // degrees, steeper surfaces are not treads; [0, 20]
  float min_riser = 0.05f;           // m, smallest riser; (0, max_riser)
  float max_riser = 0.25f;           // m, largest riser; (min_riser, 1]
  float min_tread_depth = 0.15f;     // m, smallest going; (0, max_tread_depth)
  float max_tread_depth = 0.6f;      // m, largest going (deeper is a landing); (min, 5]
  float min_width = 0.4f;            // m, narrowest tread; (0, 20]
  float max_axis_angle_deg = 15.0f;  // degrees between consecutive treads' axes; [0, 90]
  int min_treads = 2;                // fewer treads in a row are not a flight; [1, 1000]
  TreadBoundaryOptions boundary;     // §3.4 settings
};

struct StairFlight {
  std::vector<std::int32_t> tread_surfaces;  // T surface indices, bottom to top
  std::vector<TreadBoundary> boundaries;     // T tread boundaries B_{m,n}
  std::int32_t lower_landing = -1;           // surface below the first riser, -1 if none
  std::int32_t upper_landing = -1;           // surface above the last riser, -1 if none
  float direction[3] = {1, 0, 0};            // unit, horizontal, up the flight
  std::int32_t step_count = 0;               // risers (T - 1, plus one per landing found)
  std::vector<float> riser_heights;          // step_count, m, bottom to top
  std::vector<float> tread_depths;           // T, m, this tread's nosing to the next riser
  std::vector<float> nosings;                // (T + 1 if upper_landing) x 6: the front edge
                                             // of each tread bottom to top, then the upper
                                             // landing's; two endpoints (x,y,z) each
  float width = 0;                           // m, median tread width across the flight
  float rise = 0, run = 0;                   // m, total height and horizontal length
};

struct StairFlightsResult {
  std::vector<StairFlight> flights;
  std::vector<std::uint8_t> surface_is_tread;  // surface_count flags
};

// points: Q (count x 3); point_surface: count labels (-1 or a surface index);
// surface_count > every label. No stairs gives an empty result.
StairFlightsResult detect_stair_flights(const float* points, std::size_t count,
                                        const std::int32_t* point_surface,
                                        std::int32_t surface_count,
                                        const StairFlightOptions& options = {},
                                        Progress* progress = nullptr);

void validate(const StairFlightOptions& options);

}  // namespace asiswalk::env
