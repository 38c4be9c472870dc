#include "asiswalk/env/tread_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk::env {

void validate(const TreadBoundaryOptions& o) {
  auto bad = [](const char* f, const std::string& why) {
    throw ParameterError(std::string("TreadBoundaryOptions.") + f, why);
  };
  if (o.neighbours < 1 || o.neighbours > 1024) bad("neighbours", "must be in [1, 1024]");
  if (!(o.max_neighbour_distance > 0 && o.max_neighbour_distance <= 1))
    bad("max_neighbour_distance", "must be in (0, 1] m");
  if (!(o.max_height_offset > 0 && o.max_height_offset <= 1))
    bad("max_height_offset", "must be in (0, 1] m");
  if (!(o.rdp_tolerance >= 0 && o.rdp_tolerance <= 1)) bad("rdp_tolerance", "must be in [0, 1] m");
  if (o.iterations < 1 || o.iterations > 10) bad("iterations", "must be in [1, 10]");
  if (!(o.edge_sample_spacing >= 0 && o.edge_sample_spacing <= 1))
    bad("edge_sample_spacing", "must be in [0, 1] m");
}

std::vector<std::int32_t> convex_hull_xy(const float* xyz, const std::vector<std::int32_t>& idx) {
  std::vector<std::int32_t> p = idx;
  auto x = [&](std::int32_t i) { return double(xyz[3 * i]); };
  auto y = [&](std::int32_t i) { return double(xyz[3 * i + 1]); };
  std::sort(p.begin(), p.end(), [&](std::int32_t a, std::int32_t b) {
    return x(a) < x(b) || (x(a) == x(b) && (y(a) < y(b) || (y(a) == y(b) && a < b)));
  });
  p.erase(std::unique(p.begin(), p.end(),
                      [&](std::int32_t a, std::int32_t b) { return x(a) == x(b) && y(a) == y(b); }),
          p.end());
  if (p.size() < 3) return p;
  auto cross = [&](std::int32_t o, std::int32_t a, std::int32_t b) {
    return (x(a) - x(o)) * (y(b) - y(o)) - (y(a) - y(o)) * (x(b) - x(o));
  };
  std::vector<std::int32_t> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

namespace {

void rdp(const std::vector<float>& xy, std::size_t stride, std::size_t n, std::size_t a,
         std::size_t b, float tol, std::vector<std::uint8_t>& keep) {
  // Open chain a -> b (indices modulo n, b after a).
  const float ax = xy[stride * (a % n)], ay = xy[stride * (a % n) + 1];
  const float bx = xy[stride * (b % n)], by = xy[stride * (b % n) + 1];
  const double dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
  double worst = -1;
  std::size_t at = a;
  for (std::size_t i = a + 1; i < b; ++i) {
    const float px = xy[stride * (i % n)], py = xy[stride * (i % n) + 1];
    double d = len > 1e-12 ? std::abs(dx * (py - ay) - dy * (px - ax)) / len
                           : std::hypot(px - ax, py - ay);
    if (d > worst) { worst = d; at = i; }
  }
  if (worst > tol) {
    keep[at % n] = 1;
    rdp(xy, stride, n, a, at, tol, keep);
    rdp(xy, stride, n, at, b, tol, keep);
  }
}

}  // namespace

std::vector<std::int32_t> simplify_closed_polygon(const std::vector<float>& xy, std::size_t stride,
                                                  float tolerance) {
  const std::size_t n = xy.size() / stride;
  std::vector<std::int32_t> out;
  if (n <= 3) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(std::int32_t(i));
    return out;
  }
  // Anchor on the vertex pair farthest apart: both lie on any reasonable simplification.
  std::size_t i0 = 0, i1 = 0;
  double best = -1;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      double d = std::hypot(xy[stride * i] - xy[stride * j], xy[stride * i + 1] - xy[stride * j + 1]);
      if (d > best) { best = d; i0 = i; i1 = j; }
    }
  std::vector<std::uint8_t> keep(n, 0);
  keep[i0] = keep[i1] = 1;
  rdp(xy, stride, n, i0, i1, tolerance, keep);
  rdp(xy, stride, n, i1, i0 + n, tolerance, keep);
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(std::int32_t(i));
  return out;
}

TreadBoundary tread_boundary(const float* q, std::size_t count, const KdIndex<3>& index,
                             const std::vector<std::int32_t>& tread_points,
                             const TreadBoundaryOptions& o) {
  validate(o);
  TreadBoundary out;
  for (std::int32_t i : tread_points)
    if (i < 0 || std::size_t(i) >= count)
      throw ParameterError("tread_points", "index " + std::to_string(i) + " is not a point of Q");
  if (tread_points.empty()) return out;
  std::vector<float> z;
  for (std::int32_t i : tread_points) z.push_back(q[3 * i + 2]);
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  out.height = z[z.size() / 2];

  std::vector<std::int32_t> w = tread_points;
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end()), w.end());
  std::vector<std::uint32_t> nbr;
  std::vector<float> dist;
  for (int it = 0; it < o.iterations; ++it) {
    std::vector<std::int32_t> hull = convex_hull_xy(q, w);  // H_{m,n}
    std::vector<std::int32_t> added;
    auto search = [&](float x, float y) {
      float p[3] = {x, y, out.height};
      index.knn(p, std::size_t(o.neighbours), nbr, dist);  // N_k
      for (std::size_t s = 0; s < nbr.size(); ++s) {
        if (dist[s] > o.max_neighbour_distance) break;
        std::int32_t u = std::int32_t(nbr[s]);
        if (std::abs(q[3 * u + 2] - out.height) <= o.max_height_offset) added.push_back(u);
      }
    };
    for (std::size_t h = 0; h < hull.size(); ++h) {
      const float* a = q + 3 * hull[h];
      const float* b = q + 3 * hull[(h + 1) % hull.size()];
      search(a[0], a[1]);
      if (o.edge_sample_spacing <= 0 || hull.size() < 2) continue;
      const float len = std::hypot(b[0] - a[0], b[1] - a[1]);
      const int steps = int(len / o.edge_sample_spacing);
      for (int s = 1; s < steps; ++s) {
        float t = float(s) / float(steps);
        search(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
      }
    }
    std::size_t before = w.size();
    w.insert(w.end(), added.begin(), added.end());
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
    out.added += w.size() - before;
    if (w.size() == before) break;
  }
  std::vector<std::int32_t> hull = convex_hull_xy(q, w);  // B_{m,n}
  std::vector<float> xy;
  for (std::int32_t v : hull) xy.insert(xy.end(), {q[3 * v], q[3 * v + 1]});
  for (std::int32_t k : simplify_closed_polygon(xy, 2, o.rdp_tolerance))
    out.polygon.insert(out.polygon.end(), {xy[2 * k], xy[2 * k + 1], out.height});
  out.points = std::move(w);
  return out;
}

}  // namespace asiswalk::env
