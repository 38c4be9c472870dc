#pragma once
// Walk surfaces (native/asiswalk/env/walk_surface.hpp) as a dict of numpy arrays: one
// conversion for the walk-surface stage (cloud.cpp) and the whole model (env.cpp).
#include <pybind11/pybind11.h>

#include <vector>

#include "asiswalk/env/walk_surface.hpp"

namespace asiswalk::bindings {

// Keys: point_count, first_point, centroid (K,3) float64, normal (K,3), slope_deg, z_min,
// z_max, bbox (K,4: xmin ymin xmax ymax), area, component, reachable (K,) uint8,
// links (L,2) int32, link_height_gap (L,).
pybind11::dict surfaces_to_python(const std::vector<env::WalkSurface>& surfaces,
                                  const std::vector<env::SurfaceLink>& links);

}  // namespace asiswalk::bindings
