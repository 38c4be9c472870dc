#pragma once
// The points of each walk surface W_k, from per-point labels: members[k] lists, in
// increasing order, the indices of the finite points labelled k. Shared by the stages
// that work surface by surface (navigation graph, stair flights, ramps).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "asiswalk/error.hpp"

namespace asiswalk::env {

// points: count x 3 metres; point_surface: count labels in [-1, surface_count), -1 = not walk.
// Throws ParameterError for null data, a negative surface_count or a label out of range.
inline std::vector<std::vector<std::int32_t>> surface_members(const float* points,
                                                              const std::int32_t* point_surface,
                                                              std::size_t count,
                                                              std::int32_t surface_count) {
  if (count > 0 && (!points || !point_surface))
    throw ParameterError("points", "null data for a non-empty cloud");
  if (surface_count < 0) throw ParameterError("surface_count", "must be >= 0");
  std::vector<std::vector<std::int32_t>> members(surface_count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::int32_t s = point_surface[i];
    if (s < -1 || s >= surface_count)
      throw ParameterError("point_surface", "label " + std::to_string(s) + " at point " +
                                                std::to_string(i) + " is not in [-1, " +
                                                std::to_string(surface_count) + ")");
    const float* p = points + 3 * i;
    if (s >= 0 && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))
      members[s].push_back(std::int32_t(i));
  }
  return members;
}

}  // namespace asiswalk::env
