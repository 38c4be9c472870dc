#pragma once
// The environment model of method §3 (Fig. 2): down-sampled points Q with normals,
// walk surfaces W = {W_k}, navigation graph G_N, stair flights with tread boundaries
// B_{m,n}, and ramps, plus the obstacle points the router keeps clear of.
// Built by env/build_environment_model.hpp; on disk see docs/environment_model.md.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"
#include "asiswalk/env/ramps.hpp"
#include "asiswalk/env/stair_flights.hpp"
#include "asiswalk/env/walk_surface.hpp"

namespace asiswalk::env {

struct EnvironmentModel {
  std::array<double, 3> origin{0, 0, 0};       // world metres of the local frame (world = local + origin)
  std::vector<float> points;                   // Q: M x 3, local metres
  std::vector<float> normals;                  // M x 3, unit (NaN rows where degenerate)
  std::vector<float> curvature;                // M, surface variation (NaN where degenerate)
  std::vector<std::int32_t> point_surface;     // M, walk surface k of each point, -1 = not walk
  std::vector<WalkSurface> surfaces;           // K
  std::vector<SurfaceLink> surface_links;      // surfaces within a step of each other
  NavGraph nav_graph;                          // G_N
  std::vector<StairFlight> flights;            // m = 0..
  std::vector<Ramp> ramps;
  std::vector<std::int32_t> obstacle_point_indices;  // into Q: walls/obstacles at body height
  std::vector<std::pair<std::string, double>> timings;  // stage -> seconds, in pipeline order
  std::size_t input_points = 0;                // points given
  std::size_t dropped_nonfinite = 0;           // of those, NaN/inf (ignored)
  std::size_t degenerate_normals = 0;          // points of Q without a normal

  std::size_t point_count() const { return point_surface.size(); }
};

}  // namespace asiswalk::env
