#include "asiswalk/route/snap.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "asiswalk/error.hpp"

namespace asiswalk::route {

namespace {
// Squared distance in plan from q to the segment a-b.
double segment_distance2(double qx, double qy, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay;
  const double len2 = ux * ux + uy * uy;
  double t = len2 > 0 ? ((qx - ax) * ux + (qy - ay) * uy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = ax + t * ux - qx, dy = ay + t * uy - qy;
  return dx * dx + dy * dy;
}
}  // namespace

SnapResult snap_to_graph(const env::NavGraph& g, const std::uint8_t* node_ok, const float* obstacles,
                         std::size_t m, const float point[3], const SnapOptions& o,
                         const float* surface, std::size_t surface_count) {
  if (!(o.max_distance_m > 0) || !std::isfinite(o.max_distance_m))
    throw ParameterError("max_snap_distance_m", "must be finite and > 0 m");
  if (!(o.wall_clearance_m >= 0)) throw ParameterError("wall_clearance_m", "must be >= 0 m");
  if (o.candidates < 1) throw ParameterError("snap_candidates", "must be >= 1");
  if (!(o.excluded_tolerance_m >= 0)) throw ParameterError("excluded_tolerance_m", "must be >= 0 m");
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(point[d])) throw ParameterError("point", "has a non-finite coordinate");
  if (!(o.node_reach_m >= o.max_distance_m)) throw ParameterError("node_reach_m", "must be >= max_snap_distance_m");
  SnapResult r;
  const std::size_t v = g.node_count();
  const bool with_surface = surface && surface_count > 0;
  if (with_surface) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < surface_count; ++k) {
      const float* q = &surface[3 * k];
      const double dx = q[0] - point[0], dy = q[1] - point[1], dz = q[2] - point[2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    r.surface_distance_m = static_cast<float>(std::sqrt(best));
  }
  const float reach = with_surface ? o.node_reach_m : o.max_distance_m;
  std::vector<std::pair<float, std::int32_t>> near;  // usable nodes within reach
  for (std::size_t i = 0; i < v; ++i) {
    const float* p = &g.node_position[3 * i];
    const float dx = p[0] - point[0], dy = p[1] - point[1], dz = p[2] - point[2];
    const float d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (d < r.nearest_distance_m) { r.nearest_distance_m = d; r.nearest_node = static_cast<std::int32_t>(i); }
    if (d <= reach && (!node_ok || node_ok[i])) near.emplace_back(d, static_cast<std::int32_t>(i));
  }
  if (!with_surface) r.surface_distance_m = r.nearest_distance_m;
  if (r.surface_distance_m > o.max_distance_m) {
    r.outcome = SnapOutcome::OffSurface;
    return r;
  }
  std::sort(near.begin(), near.end());
  if (!near.empty() && near.front().first > r.nearest_distance_m + o.excluded_tolerance_m) near.clear();
  if (near.empty()) {
    r.outcome = r.nearest_distance_m <= reach ? SnapOutcome::Excluded : SnapOutcome::OffSurface;
    return r;
  }
  if (near.size() > static_cast<std::size_t>(o.candidates)) near.resize(o.candidates);
  // Obstacle points near enough to matter (plan box around the point, reach + clearance).
  const float box = near.back().first + o.wall_clearance_m;
  std::vector<float> local;
  for (std::size_t k = 0; k < m; ++k) {
    const float* q = &obstacles[3 * k];
    if (std::fabs(q[0] - point[0]) <= box && std::fabs(q[1] - point[1]) <= box &&
        std::fabs(q[2] - point[2]) <= box + o.wall_band_high_m)
      local.insert(local.end(), q, q + 3);
  }
  const double c2 = static_cast<double>(o.wall_clearance_m) * o.wall_clearance_m;
  for (const auto& [d, node] : near) {
    const float* t = &g.node_position[3 * node];
    bool blocked = false;
    for (std::size_t k = 0; k < local.size() && !blocked; k += 3) {
      const float h = local[k + 2] - t[2];
      if (h < o.wall_band_low_m || h > o.wall_band_high_m) continue;
      blocked = segment_distance2(local[k], local[k + 1], point[0], point[1], t[0], t[1]) < c2;
    }
    if (!blocked) {
      r.outcome = SnapOutcome::Snapped;
      r.node = node;
      r.distance_m = d;
      return r;
    }
  }
  r.outcome = SnapOutcome::InsideObstacle;
  return r;
}

}  // namespace asiswalk::route
