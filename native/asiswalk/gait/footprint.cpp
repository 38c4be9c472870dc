#include "asiswalk/gait/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

namespace {

Eigen::Vector3d horizontal_unit(const Eigen::Vector3d& v, const char* name) {
  if (!v.allFinite()) throw ParameterError(name, "is not finite");
  Eigen::Vector3d h(v.x(), v.y(), 0.0);
  const double n = h.norm();
  if (!(n > 1e-9)) throw ParameterError(name, "has no horizontal component");
  return h / n;
}

void check_distance(double v, const char* name, bool allow_zero) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
    throw ParameterError(name, allow_zero ? "must be a finite distance >= 0"
                                          : "must be a finite distance > 0");
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

LocomotionTarget locomotion_target(ConstDoubles s, const Eigen::Vector3d& pelvis,
                                   std::size_t from_index, const LocomotionTargetOptions& o) {
  if (s.size < 6 || s.size % 3 != 0)
    throw ParameterError("trajectory", "expected shape (K, 3) with K >= 2");
  require_finite(s, "trajectory");
  if (!pelvis.allFinite()) throw ParameterError("pelvis", "is not finite");
  if (o.lookahead < 1) throw ParameterError("lookahead", "must be >= 1");
  const std::size_t k_count = s.size / 3;
  if (from_index >= k_count) throw ParameterError("from_index", "is beyond the trajectory");
  auto pt = [&](std::size_t i) { return Eigen::Vector3d(s[3 * i], s[3 * i + 1], s[3 * i + 2]); };
  auto passed = [&](std::size_t j) {
    const Eigen::Vector3d tangent = pt(std::min(j + 1, k_count - 1)) - pt(j == 0 ? 0 : j - 1);
    return (pelvis - pt(j)).dot(tangent) >= 0.0;
  };
  LocomotionTarget r;
  std::size_t k = from_index;
  while (k + 1 < k_count && passed(k + 1)) ++k;
  r.passed_index = k;
  r.subgoal_index = std::min(k + o.lookahead, k_count - 1);
  r.subgoal = pt(r.subgoal_index);
  Eigen::Vector3d d = r.subgoal - pelvis;
  if (d.norm() <= 1e-3) {
    r.at_goal = r.subgoal_index == k_count - 1;
    d = pt(k_count - 1) - pt(k_count - 2);  // keep the last heading
    if (d.norm() <= 1e-12) throw ParameterError("trajectory", "ends with two equal points");
  }
  r.direction = d.normalized();
  Eigen::Vector3d h(d.x(), d.y(), 0.0);
  if (h.norm() > 1e-12) r.horizontal_direction = h.normalized();
  return r;
}

FootprintResult find_flat_footprint(ConstPoints w, const Eigen::Vector3d& heel,
                                    const Eigen::Vector3d& direction, double stride,
                                    const FootprintSearchOptions& o) {
  if (!heel.allFinite()) throw ParameterError("heel", "is not finite");
  const Eigen::Vector3d vh = horizontal_unit(direction, "direction");
  check_distance(stride, "stride", true);
  check_distance(o.radius, "radius", false);
  check_distance(o.height_below, "height_below", true);
  check_distance(o.height_above, "height_above", true);
  check_distance(o.link_distance, "link_distance", false);
  if (w.count > 0 && w.data == nullptr) throw ParameterError("walk_surface", "has no data");

  FootprintResult r;
  r.search_centre = heel + stride * vh;
  const double cx = r.search_centre.x(), cy = r.search_centre.y();
  const double zlo = heel.z() - o.height_below, zhi = heel.z() + o.height_above;
  const double r2 = o.radius * o.radius;
  std::vector<std::int32_t> inside;
  for (std::size_t i = 0; i < w.count; ++i) {
    const float* p = w[i];
    const double dx = p[0] - cx, dy = p[1] - cy;
    if (dx * dx + dy * dy <= r2 && p[2] >= zlo && p[2] <= zhi)
      inside.push_back(static_cast<std::int32_t>(i));
  }
  r.points_in_search = inside.size();
  if (inside.empty()) return r;

  // Clusters by union-find over plan neighbours, found through a grid of link-sized cells
  // (sorted cell keys: deterministic, no hashing).
  const std::size_t m = inside.size();
  const double cell = o.link_distance, l2 = cell * cell;
  struct Key { std::int64_t gx, gy; int idx; };
  std::vector<Key> keys(m);
  for (std::size_t j = 0; j < m; ++j) {
    const float* p = w[inside[j]];
    keys[j] = {static_cast<std::int64_t>(std::floor((p[0] - cx) / cell)),
               static_cast<std::int64_t>(std::floor((p[1] - cy) / cell)), static_cast<int>(j)};
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.gx != b.gx ? a.gx < b.gx : a.gy != b.gy ? a.gy < b.gy : a.idx < b.idx;
  });
  std::vector<int> parent(m);
  std::iota(parent.begin(), parent.end(), 0);
  auto lower = [&](std::int64_t gx, std::int64_t gy) {
    return std::lower_bound(keys.begin(), keys.end(), Key{gx, gy, -1}, [](const Key& a, const Key& b) {
      return a.gx != b.gx ? a.gx < b.gx : a.gy != b.gy ? a.gy < b.gy : a.idx < b.idx;
    });
  };
  for (const Key& a : keys) {
    const float* pa = w[inside[a.idx]];
    for (std::int64_t ox = -1; ox <= 1; ++ox) {
      for (std::int64_t oy = -1; oy <= 1; ++oy) {
        for (auto it = lower(a.gx + ox, a.gy + oy);
             it != keys.end() && it->gx == a.gx + ox && it->gy == a.gy + oy; ++it) {
          if (it->idx <= a.idx) continue;
          const float* pb = w[inside[it->idx]];
          const double dx = double(pa[0]) - pb[0], dy = double(pa[1]) - pb[1];
          if (dx * dx + dy * dy <= l2) {
            const int ra = find_root(parent, a.idx), rb = find_root(parent, it->idx);
            if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
          }
        }
      }
    }
  }
  // Largest cluster; the root is its smallest member, so ties go to the lowest index.
  std::vector<std::size_t> size(m, 0);
  for (std::size_t j = 0; j < m; ++j) ++size[find_root(parent, static_cast<int>(j))];
  std::size_t best = 0;
  for (std::size_t j = 0; j < m; ++j) {
    if (size[j] > 0) ++r.cluster_count;
    if (size[j] > size[best]) best = j;
  }
  if (size[best] < std::max<std::size_t>(o.min_points, 1)) return r;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < m; ++j) {
    if (find_root(parent, static_cast<int>(j)) != static_cast<int>(best)) continue;
    r.cluster.push_back(inside[j]);
    const float* p = w[inside[j]];
    sum += Eigen::Vector3d(p[0], p[1], p[2]);
  }
  r.found = true;
  r.footprint = sum / static_cast<double>(r.cluster.size());
  r.stride = std::hypot(r.footprint.x() - heel.x(), r.footprint.y() - heel.y());
  return r;
}

StairFootprintResult find_stair_footprint(const Eigen::Vector3d& heel,
                                          const Eigen::Vector3d& direction, double stride,
                                          const Eigen::Vector3d& nosing_point,
                                          const Eigen::Vector3d& into_tread,
                                          const StairFootprintOptions& o) {
  if (!heel.allFinite()) throw ParameterError("heel", "is not finite");
  if (!nosing_point.allFinite()) throw ParameterError("nosing_point", "is not finite");
  const Eigen::Vector3d f = horizontal_unit(direction, "direction");
  const Eigen::Vector3d u = horizontal_unit(into_tread, "into_tread");
  check_distance(stride, "stride", true);
  check_distance(o.foot_length, "foot_length", false);
  if (!(o.on_tread_fraction > 0.0 && o.on_tread_fraction <= 1.0))
    throw ParameterError("on_tread_fraction", "must be in (0, 1]");
  if (!(o.min_crossing_cos >= 0.0 && o.min_crossing_cos < 1.0))
    throw ParameterError("min_crossing_cos", "must be in [0, 1)");

  StairFootprintResult r;
  const double fu = f.dot(u);
  if (std::abs(fu) < o.min_crossing_cos) return r;  // walking along the nosing
  r.ascending = fu > 0.0;
  const double lf = o.foot_length, q = o.on_tread_fraction;
  // Signed distance s(p) = (p - n) . u, positive on the tread. The heel-toe segment
  // spans s(heel) .. s(heel) + L_f fu; require its tread-side part to be q L_f |fu|.
  const double s_heel = r.ascending ? -(1.0 - q) * lf * fu : q * lf * (-fu);
  Eigen::Vector3d pf = heel + stride * f;
  pf.z() = nosing_point.z();
  const double s_pf = (pf - nosing_point).dot(u);
  r.heel = pf + ((s_heel - s_pf) / fu) * f;  // slide along f onto the required line
  r.heel.z() = nosing_point.z();
  r.toe = r.heel + lf * f;
  const double s0 = (r.heel - nosing_point).dot(u), s1 = (r.toe - nosing_point).dot(u);
  const double on = std::max(0.0, std::max(s0, s1)) - std::max(0.0, std::min(s0, s1));
  r.on_tread_length = std::abs(fu) > 0 ? on / std::abs(fu) : 0.0;
  r.stride = std::hypot(r.heel.x() - heel.x(), r.heel.y() - heel.y());
  r.found = true;
  return r;
}

}  // namespace asiswalk::gait
