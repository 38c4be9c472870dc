#include "asiswalk/sim/scanner_sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "asiswalk/cloud/parallel_for.hpp"
#include "asiswalk/error.hpp"

namespace asiswalk::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Counter-based random numbers: the same (seed, station, row, column) always gives the
// same values, whichever thread casts the ray.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline double to_unit(std::uint64_t x) {  // (0, 1)
  return (static_cast<double>(x >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

struct Box {
  float c[3], h[3], r[9];  // r row-major, columns = local axes
};

struct Node {
  float lo[3], hi[3];
  int left = -1, right = -1;  // children, or -1 for a leaf
  int first = 0, count = 0;   // leaf: boxes order[first, first+count)
};

class Bvh {
 public:
  explicit Bvh(std::vector<Box> boxes) : boxes_(std::move(boxes)) {
    const std::size_t n = boxes_.size();
    lo_.resize(n * 3);
    hi_.resize(n * 3);
    for (std::size_t b = 0; b < n; ++b) {
      const Box& x = boxes_[b];
      for (int i = 0; i < 3; ++i) {
        // World extent of an oriented box along axis i: sum_j |R[i][j]| h_j.
        float e = std::fabs(x.r[i * 3 + 0]) * x.h[0] + std::fabs(x.r[i * 3 + 1]) * x.h[1] +
                  std::fabs(x.r[i * 3 + 2]) * x.h[2];
        lo_[b * 3 + i] = x.c[i] - e;
        hi_[b * 3 + i] = x.c[i] + e;
      }
    }
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.reserve(2 * n + 1);
    build(0, static_cast<int>(n));
  }

  // Nearest hit distance along the ray (unit direction), or +inf.
  float cast(const float o[3], const float d[3], float tmax) const {
    float inv[3];
    for (int i = 0; i < 3; ++i) inv[i] = 1.0f / (std::fabs(d[i]) > 1e-12f ? d[i] : 1e-12f);
    float best = tmax;
    int stack[128];
    int sp = 0;
    stack[sp++] = 0;
    while (sp) {
      const Node& nd = nodes_[stack[--sp]];
      if (!aabb_hit(nd.lo, nd.hi, o, inv, best)) continue;
      if (nd.left < 0) {
        for (int k = nd.first; k < nd.first + nd.count; ++k) {
          float t = box_hit(boxes_[order_[k]], o, d);
          if (t < best) best = t;
        }
      } else if (sp < 126) {
        stack[sp++] = nd.left;
        stack[sp++] = nd.right;
      }
    }
    return best;
  }

 private:
  static bool aabb_hit(const float lo[3], const float hi[3], const float o[3], const float inv[3],
                       float tmax) {
    float t0 = 0.0f, t1 = tmax;
    for (int i = 0; i < 3; ++i) {
      float a = (lo[i] - o[i]) * inv[i], b = (hi[i] - o[i]) * inv[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Slab test in the box's own frame; the entry distance, or +inf (rays starting inside
  // a box see nothing of it: stations sit in free space).
  static float box_hit(const Box& x, const float o[3], const float d[3]) {
    float t0 = 0.0f, t1 = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 3; ++i) {
      float ol = 0, dl = 0;
      for (int j = 0; j < 3; ++j) {
        ol += x.r[j * 3 + i] * (o[j] - x.c[j]);
        dl += x.r[j * 3 + i] * d[j];
      }
      if (std::fabs(dl) < 1e-12f) {
        if (std::fabs(ol) > x.h[i]) return std::numeric_limits<float>::infinity();
        continue;
      }
      float a = (-x.h[i] - ol) / dl, b = (x.h[i] - ol) / dl;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return std::numeric_limits<float>::infinity();
    }
    return t0 > 0.0f ? t0 : std::numeric_limits<float>::infinity();
  }

  int build(int first, int count) {
    int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Node nd;
    for (int i = 0; i < 3; ++i) {
      nd.lo[i] = std::numeric_limits<float>::max();
      nd.hi[i] = -std::numeric_limits<float>::max();
    }
    for (int k = first; k < first + count; ++k)
      for (int i = 0; i < 3; ++i) {
        nd.lo[i] = std::min(nd.lo[i], lo_[order_[k] * 3 + i]);
        nd.hi[i] = std::max(nd.hi[i], hi_[order_[k] * 3 + i]);
      }
    if (count <= 4) {
      nd.first = first;
      nd.count = count;
      nodes_[id] = nd;
      return id;
    }
    int axis = 0;
    float ext = -1;
    for (int i = 0; i < 3; ++i)
      if (nd.hi[i] - nd.lo[i] > ext) ext = nd.hi[i] - nd.lo[i], axis = i;
    int mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](int a, int b) {
                       float ca = lo_[a * 3 + axis] + hi_[a * 3 + axis];
                       float cb = lo_[b * 3 + axis] + hi_[b * 3 + axis];
                       return ca < cb || (ca == cb && a < b);
                     });
    nd.left = build(first, mid - first);
    nd.right = build(mid, first + count - mid);
    nodes_[id] = nd;
    return id;
  }

  std::vector<Box> boxes_;
  std::vector<float> lo_, hi_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

void check_option(bool ok, const char* name, const std::string& problem) {
  if (!ok) throw ParameterError(std::string("options.") + name, problem);
}

}  // namespace

ScanResult simulate_scan(const SceneView& scene, const float* stations, std::size_t station_count,
                         const ScanOptions& o, Progress* progress) {
  check_option(o.horizontal_step_deg > 0.005 && o.horizontal_step_deg <= 10,
               "horizontal_step_deg", "must be in (0.005, 10] degrees");
  check_option(o.vertical_step_deg > 0.005 && o.vertical_step_deg <= 10, "vertical_step_deg",
               "must be in (0.005, 10] degrees");
  check_option(o.min_elevation_deg >= -90 && o.min_elevation_deg < o.max_elevation_deg &&
                   o.max_elevation_deg <= 90,
               "min_elevation_deg", "need -90 <= min_elevation_deg < max_elevation_deg <= 90");
  check_option(o.min_range >= 0 && std::isfinite(o.min_range), "min_range", "must be >= 0");
  check_option(o.max_range > o.min_range && std::isfinite(o.max_range), "max_range",
               "must be finite and > min_range");
  check_option(o.range_noise_sigma >= 0 && o.range_noise_sigma <= 0.1, "range_noise_sigma",
               "must be in [0, 0.1] metres");
  check_option(o.angular_jitter >= 0 && o.angular_jitter <= 0.5, "angular_jitter",
               "must be in [0, 0.5] steps");
  if (scene.box_count == 0 || !scene.box_center || !scene.box_half)
    throw ParameterError("scene", "no boxes");
  if (station_count == 0 || !stations) throw ParameterError("stations", "no stations");
  for (std::size_t s = 0; s < station_count * 3; ++s)
    if (!std::isfinite(stations[s]))
      throw ParameterError("stations", "station " + std::to_string(s / 3) + " is not finite");

  std::vector<Box> boxes(scene.box_count);
  for (std::size_t b = 0; b < scene.box_count; ++b) {
    Box& x = boxes[b];
    for (int i = 0; i < 3; ++i) {
      x.c[i] = scene.box_center[b * 3 + i];
      x.h[i] = scene.box_half[b * 3 + i];
      if (!std::isfinite(x.c[i]) || !(x.h[i] > 0) || !std::isfinite(x.h[i]))
        throw ParameterError("scene", "box " + std::to_string(b) +
                                          ": centre must be finite and half extents > 0");
    }
    for (int k = 0; k < 9; ++k)
      x.r[k] = scene.box_axes ? scene.box_axes[b * 9 + k] : (k % 4 == 0 ? 1.0f : 0.0f);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        float dot = 0;
        for (int k = 0; k < 3; ++k) dot += x.r[k * 3 + i] * x.r[k * 3 + j];
        if (!(std::fabs(dot - (i == j ? 1.0f : 0.0f)) < 1e-3f))
          throw ParameterError("scene", "box " + std::to_string(b) +
                                            ": rotation is not orthonormal");
      }
  }
  Bvh bvh(std::move(boxes));

  const double hstep = o.horizontal_step_deg * kPi / 180.0;
  const double vstep = o.vertical_step_deg * kPi / 180.0;
  const std::size_t cols = static_cast<std::size_t>(std::llround(360.0 / o.horizontal_step_deg));
  const std::size_t rows = static_cast<std::size_t>(
      std::floor((o.max_elevation_deg - o.min_elevation_deg) / o.vertical_step_deg + 1e-9)) + 1;
  const double emin = o.min_elevation_deg * kPi / 180.0;
  const std::size_t items = rows * station_count;

  // One output buffer per (station, row), filled by whichever thread takes it.
  std::vector<std::vector<float>> out(items);
  cloud::parallel_for(
      items, 8, o.threads,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t it = b; it < e; ++it) {
          const std::size_t s = it / rows, row = it % rows;
          const float org[3] = {stations[s * 3], stations[s * 3 + 1], stations[s * 3 + 2]};
          std::vector<float>& buf = out[it];
          buf.reserve(cols * 3 / 2);
          const std::uint64_t row_key =
              splitmix64(o.seed ^ splitmix64((static_cast<std::uint64_t>(s) << 32) | row));
          for (std::size_t c = 0; c < cols; ++c) {
            std::uint64_t k = splitmix64(row_key + c);
            double u1 = to_unit(k), u2 = to_unit(k = splitmix64(k));
            double u3 = to_unit(k = splitmix64(k)), u4 = to_unit(splitmix64(k));
            double el = emin + vstep * (row + o.angular_jitter * (2 * u3 - 1));
            double az = hstep * (c + o.angular_jitter * (2 * u4 - 1));
            el = std::clamp(el, -kPi / 2, kPi / 2);
            float d[3] = {static_cast<float>(std::cos(el) * std::cos(az)),
                          static_cast<float>(std::cos(el) * std::sin(az)),
                          static_cast<float>(std::sin(el))};
            float t = bvh.cast(org, d, static_cast<float>(o.max_range));
            if (!(t < o.max_range) || t < o.min_range) continue;
            // Box-Muller: one Gaussian range error per ray.
            double noise = o.range_noise_sigma * std::sqrt(-2.0 * std::log(u1)) *
                           std::cos(2 * kPi * u2);
            float r = static_cast<float>(t + noise);
            buf.push_back(org[0] + d[0] * r);
            buf.push_back(org[1] + d[1] * r);
            buf.push_back(org[2] + d[2] * r);
          }
        }
      },
      progress, "scan");

  ScanResult res;
  res.rays_cast = items * cols;
  std::size_t total = 0;
  for (auto& v : out) total += v.size();
  res.positions.reserve(total);
  res.station.reserve(total / 3);
  for (std::size_t it = 0; it < items; ++it) {
    res.positions.insert(res.positions.end(), out[it].begin(), out[it].end());
    res.station.insert(res.station.end(), out[it].size() / 3, static_cast<std::int32_t>(it / rows));
    std::vector<float>().swap(out[it]);  // free as we go
  }
  return res;
}

ScanResult simulate_scan(const std::vector<OrientedBox>& boxes, const std::vector<float>& stations,
                         const ScanOptions& options, Progress* progress) {
  if (stations.size() % 3) throw ParameterError("stations", "expected S x 3 floats");
  std::vector<float> c(boxes.size() * 3), h(boxes.size() * 3), r(boxes.size() * 9);
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    std::copy(boxes[b].center, boxes[b].center + 3, c.begin() + b * 3);
    std::copy(boxes[b].half, boxes[b].half + 3, h.begin() + b * 3);
    std::copy(boxes[b].axes, boxes[b].axes + 9, r.begin() + b * 9);
  }
  SceneView view{c.data(), h.data(), r.data(), boxes.size()};
  return simulate_scan(view, stations.data(), stations.size() / 3, options, progress);
}

OrientedBox axis_box(float xmin, float ymin, float zmin, float xmax, float ymax, float zmax) {
  OrientedBox b;
  b.center[0] = 0.5f * (xmin + xmax);
  b.center[1] = 0.5f * (ymin + ymax);
  b.center[2] = 0.5f * (zmin + zmax);
  b.half[0] = 0.5f * (xmax - xmin);
  b.half[1] = 0.5f * (ymax - ymin);
  b.half[2] = 0.5f * (zmax - zmin);
  return b;
}

OrientedBox ramp_slab_x(float x0, float z0, float x1, float z1, float ymin, float ymax,
                        float thickness) {
  OrientedBox b;
  const float dx = x1 - x0, dz = z1 - z0;
  const float len = std::sqrt(dx * dx + dz * dz);
  const float ux = dx / len, uz = dz / len;  // local x along the slope
  const float nx = -uz, nz = ux;            // local z: the top face's normal
  b.half[0] = 0.5f * len;
  b.half[1] = 0.5f * (ymax - ymin);
  b.half[2] = 0.5f * thickness;
  // Centre: middle of the top face, moved half a thickness down along the normal.
  b.center[0] = 0.5f * (x0 + x1) - nx * b.half[2];
  b.center[1] = 0.5f * (ymin + ymax);
  b.center[2] = 0.5f * (z0 + z1) - nz * b.half[2];
  const float r[9] = {ux, 0, nx, 0, 1, 0, uz, 0, nz};
  std::copy(r, r + 9, b.axes);
  return b;
}

}  // namespace asiswalk::sim
