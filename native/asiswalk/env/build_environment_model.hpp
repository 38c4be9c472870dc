#pragma once
// The whole of method §3 in one call: voxel down-sampling (§3.1) -> PCA normals (§3.1)
// -> walk surfaces (§3.2) -> stair flights with tread boundaries (§3.4) and ramps ->
// navigation graph (§3.3, treads marked). Each stage's options are grouped here; the
// stage timings come back in the model.
//
// Bad input: no finite point, or fewer than `min_points` points after down-sampling,
// is a ParameterError naming "points"; bad options name the stage's field. A cloud
// without any horizontal surface is not an error: the model then has no surfaces, an
// empty graph, no flights and no ramps (documented empty result).
#include <cstdint>

#include "asiswalk/cloud/estimate_normals.hpp"
#include "asiswalk/cloud/voxel_downsample.hpp"
#include "asiswalk/env/build_nav_graph.hpp"
#include "asiswalk/env/environment_model.hpp"
#include "asiswalk/env/ramps.hpp"
#include "asiswalk/env/stair_flights.hpp"
#include "asiswalk/env/walk_surface.hpp"
#include "asiswalk/progress.hpp"

namespace asiswalk::env {

struct EnvironmentOptions {
  cloud::VoxelDownsampleOptions downsample;  // §3.1, voxel_size in metres
  cloud::NormalEstimationOptions normals;    // §3.1
  WalkSurfaceOptions walk_surface;           // §3.2
  StairFlightOptions stairs;                 // §3.4
  RampOptions ramps;
  NavGraphOptions nav_graph;                 // §3.3
  std::int64_t min_points = 10;              // fewer points of Q is "too sparse"; [1, 1e9]
};

// positions: N x 3 float32, local metres (world = local + origin). viewpoints: optional
// S x 3 scanner positions in the same local frame (normals face them). point_viewpoint:
// optional N station index per point (or -1).
EnvironmentModel build_environment_model(const float* positions, std::size_t n,
                                         const double origin[3], const float* viewpoints,
                                         std::size_t viewpoint_count,
                                         const std::int32_t* point_viewpoint,
                                         const EnvironmentOptions& options = {},
                                         Progress* progress = nullptr);

}  // namespace asiswalk::env
