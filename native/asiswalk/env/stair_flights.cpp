#include "asiswalk/env/stair_flights.hpp"
#include "asiswalk/env/surface_members.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "asiswalk/env/plane_fit.hpp"
#include "asiswalk/error.hpp"

namespace asiswalk::env {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct SurfaceShape {
  bool tread = false;
  double z = 0;             // median height
  double cx = 0, cy = 0;    // plan centroid
  double ax = 1, ay = 0;    // major (across) axis
  double bx = 0, by = 1;    // minor (depth) axis
  double across = 0, depth = 0;  // extents, m (2nd to 98th percentile)
};

double percentile(std::vector<double>& v, double f) {
  std::size_t k = std::min(v.size() - 1, std::size_t(f * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double median_of(std::vector<double> v) { return v.empty() ? 0.0 : percentile(v, 0.5); }

}  // namespace

void validate(const StairFlightOptions& o) {
  auto bad = [](const char* f, const std::string& why) {
    throw ParameterError(std::string("StairFlightOptions.") + f, why);
  };
  if (!(o.max_tread_slope_deg >= 0 && o.max_tread_slope_deg <= 20))
    bad("max_tread_slope_deg", "must be in [0, 20] degrees");
  if (!(o.max_riser > 0 && o.max_riser <= 1)) bad("max_riser", "must be in (0, 1] m");
  if (!(o.min_riser > 0 && o.min_riser < o.max_riser)) bad("min_riser", "must be in (0, max_riser)");
  if (!(o.max_tread_depth > 0 && o.max_tread_depth <= 5))
    bad("max_tread_depth", "must be in (0, 5] m");
  if (!(o.min_tread_depth > 0 && o.min_tread_depth < o.max_tread_depth))
    bad("min_tread_depth", "must be in (0, max_tread_depth)");
  if (!(o.min_width > 0 && o.min_width <= 20)) bad("min_width", "must be in (0, 20] m");
  if (!(o.max_axis_angle_deg >= 0 && o.max_axis_angle_deg <= 90))
    bad("max_axis_angle_deg", "must be in [0, 90] degrees");
  if (o.min_treads < 1 || o.min_treads > 1000) bad("min_treads", "must be in [1, 1000]");
  validate(o.boundary);
}

StairFlightsResult detect_stair_flights(const float* points, std::size_t count,
                                        const std::int32_t* point_surface,
                                        std::int32_t surface_count,
                                        const StairFlightOptions& o, Progress* progress) {
  validate(o);
  auto members = surface_members(points, point_surface, count, surface_count);
  StairFlightsResult result;
  result.surface_is_tread.assign(surface_count, 0);
  report(progress, 0.0, "stairs");

  // Shape of each surface: is it tread-like?
  std::vector<SurfaceShape> shape(surface_count);
  for (std::int32_t k = 0; k < surface_count; ++k) {
    const auto& idx = members[k];
    if (idx.size() < 10) continue;
    PlaneFit fit = fit_plane(points, idx);
    SurfaceShape& s = shape[k];
    std::vector<double> z;
    for (auto i : idx) z.push_back(points[3 * i + 2]);
    s.z = median_of(z);
    s.cx = fit.centroid.x();
    s.cy = fit.centroid.y();
    double sxx = 0, sxy = 0, syy = 0;
    for (auto i : idx) {
      double dx = points[3 * i] - s.cx, dy = points[3 * i + 1] - s.cy;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
    double ang = 0.5 * std::atan2(2 * sxy, sxx - syy);
    s.ax = std::cos(ang);
    s.ay = std::sin(ang);
    s.bx = -s.ay;
    s.by = s.ax;
    std::vector<double> ua, ub;
    for (auto i : idx) {
      double dx = points[3 * i] - s.cx, dy = points[3 * i + 1] - s.cy;
      ua.push_back(dx * s.ax + dy * s.ay);
      ub.push_back(dx * s.bx + dy * s.by);
    }
    s.across = percentile(ua, 0.98) - percentile(ua, 0.02);
    s.depth = percentile(ub, 0.98) - percentile(ub, 0.02);
    s.tread = fit.slope_deg() <= o.max_tread_slope_deg && s.depth <= o.max_tread_depth &&
              s.depth >= 0.4 * o.min_tread_depth && s.across >= o.min_width;
  }

  // Link each tread to the nearest tread one riser up, one going ahead, overlapping.
  const double cos_axis = std::cos(o.max_axis_angle_deg * kPi / 180.0);
  std::vector<int> next(surface_count, -1), prev(surface_count, -1);
  std::vector<double> next_dist(surface_count, 0);
  for (int i = 0; i < surface_count; ++i) {
    if (!shape[i].tread) continue;
    const SurfaceShape& a = shape[i];
    double best = std::numeric_limits<double>::max();
    for (int j = 0; j < surface_count; ++j) {
      if (j == i || !shape[j].tread) continue;
      const SurfaceShape& b = shape[j];
      double dz = b.z - a.z;
      if (dz < o.min_riser || dz > o.max_riser) continue;
      if (std::abs(a.bx * b.bx + a.by * b.by) < cos_axis) continue;
      double dx = b.cx - a.cx, dy = b.cy - a.cy;
      double along = std::abs(dx * a.bx + dy * a.by), lateral = std::abs(dx * a.ax + dy * a.ay);
      if (along < o.min_tread_depth || along > o.max_tread_depth) continue;
      if (lateral > 0.5 * std::min(a.across, b.across)) continue;
      double d = std::hypot(dx, dy);
      if (d < best) {
        best = d;
        next[i] = j;
        next_dist[i] = d;
      }
    }
  }
  for (int i = 0; i < surface_count; ++i) {
    int j = next[i];
    if (j < 0) continue;
    if (prev[j] < 0 || next_dist[i] < next_dist[prev[j]]) {
      if (prev[j] >= 0) next[prev[j]] = -1;
      prev[j] = i;
    } else {
      next[i] = -1;
    }
  }

  KdIndex<3> index(points, count, 3);
  std::vector<std::vector<int>> chains;
  for (int i = 0; i < surface_count; ++i) {
    if (!shape[i].tread || prev[i] >= 0) continue;
    std::vector<int> chain;
    for (int k = i; k >= 0; k = next[k]) chain.push_back(k);
    if (int(chain.size()) >= o.min_treads) chains.push_back(chain);
  }
  for (std::size_t c = 0; c < chains.size(); ++c) {
    report(progress, double(c) / chains.size(), "stairs");
    const auto& chain = chains[c];
    StairFlight f;
    f.tread_surfaces.assign(chain.begin(), chain.end());
    // Direction: the treads' depth axes, signed up the flight.
    const SurfaceShape &first = shape[chain.front()], &last = shape[chain.back()];
    double ux = 0, uy = 0;
    double sx = last.cx - first.cx, sy = last.cy - first.cy;
    for (int k : chain) {
      double s = shape[k].bx * sx + shape[k].by * sy >= 0 ? 1 : -1;
      ux += s * shape[k].bx;
      uy += s * shape[k].by;
    }
    if (chain.size() == 1) {  // one tread: its depth axis, sign unknown until the landings
      ux = first.bx;
      uy = first.by;
    }
    double un = std::hypot(ux, uy);
    ux /= un;
    uy /= un;
    const double wx = -uy, wy = ux;
    const double ox = first.cx, oy = first.cy;
    auto U = [&](double x, double y) { return (x - ox) * ux + (y - oy) * uy; };
    auto Wc = [&](double x, double y) { return (x - ox) * wx + (y - oy) * wy; };
    std::vector<double> front, back, wmin, wmax, zs;
    for (int k : chain) {
      TreadBoundary b = tread_boundary(points, count, index, members[k], o.boundary);
      double umin = 1e30, umax = -1e30, lo = 1e30, hi = -1e30;
      const std::size_t nv = b.polygon.size() / 3;
      for (std::size_t v = 0; v < nv; ++v) {
        double u = U(b.polygon[3 * v], b.polygon[3 * v + 1]);
        double w = Wc(b.polygon[3 * v], b.polygon[3 * v + 1]);
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        lo = std::min(lo, w);
        hi = std::max(hi, w);
      }
      // Edge positions: the median of the enlarged W_{m,n}'s points within 1.5 cm of the
      // front (back) extreme, over the middle of the width only: the side walls' feet,
      // added near the corners, run past the nosing, and the hull vertex alone would be
      // the outermost of the noise.
      // The riser's points form a tight cluster (range noise only) at the extreme; voxels
      // straddling the nosing sit a little inside it, so the window is narrow and starts at
      // a low percentile rather than at the single outermost point.
      const double margin = std::min(0.15, 0.25 * (hi - lo));
      std::vector<double> cu;
      for (std::int32_t i : b.points) {
        double w = Wc(points[3 * i], points[3 * i + 1]);
        if (w < lo + margin || w > hi - margin) continue;
        cu.push_back(U(points[3 * i], points[3 * i + 1]));
      }
      std::vector<double> fu, bu;
      if (!cu.empty()) {
        std::vector<double> tmp = cu;
        const double cmin = percentile(tmp, 0.01), cmax = percentile(tmp, 0.99);
        for (double u : cu) {
          if (u >= cmin - 0.004 && u < cmin + 0.004) fu.push_back(u);
          if (u <= cmax + 0.004 && u > cmax - 0.004) bu.push_back(u);
        }
      }
      front.push_back(fu.empty() ? umin : median_of(fu));
      back.push_back(bu.empty() ? umax : median_of(bu));
      wmin.push_back(lo);
      wmax.push_back(hi);
      zs.push_back(b.height);
      f.boundaries.push_back(std::move(b));
      result.surface_is_tread[k] = 1;
    }
    // Landings: a level surface in a strip one riser below the first nosing / above the
    // last tread's back edge.
    auto find_landing = [&](double u0, double u1, double w0, double w1, double z0, double z1,
                            double* z_out) {
      int best = -1;
      std::size_t best_n = 0;
      for (int k = 0; k < surface_count; ++k) {
        if (result.surface_is_tread[k] && std::find(chain.begin(), chain.end(), k) != chain.end())
          continue;
        std::vector<double> z;
        for (auto i : members[k]) {
          const float* p = points + 3 * i;
          double u = U(p[0], p[1]), w = Wc(p[0], p[1]);
          if (u >= u0 && u <= u1 && w >= w0 && w <= w1 && p[2] >= z0 && p[2] <= z1)
            z.push_back(p[2]);
        }
        if (z.size() >= 5 && z.size() > best_n) {
          best_n = z.size();
          best = k;
          *z_out = median_of(z);
        }
      }
      return best;
    };
    const std::size_t T = chain.size();
    double zl = 0, zu = 0;
    double w0 = wmin.front() + 0.1, w1 = wmax.front() - 0.1;
    f.lower_landing = find_landing(front.front() - 0.5, front.front() - 0.03, w0, w1,
                                   zs.front() - o.max_riser - 0.03,
                                   zs.front() - o.min_riser + 0.03, &zl);
    w0 = wmin.back() + 0.1;
    w1 = wmax.back() - 0.1;
    f.upper_landing = find_landing(back.back() + 0.03, back.back() + 0.5, w0, w1,
                                   zs.back() + o.min_riser - 0.03,
                                   zs.back() + o.max_riser + 0.03, &zu);
    auto nosing = [&](double u, double lo, double hi, double z) {
      f.nosings.insert(f.nosings.end(),
                       {float(ox + u * ux + lo * wx), float(oy + u * uy + lo * wy), float(z),
                        float(ox + u * ux + hi * wx), float(oy + u * uy + hi * wy), float(z)});
    };
    if (f.lower_landing >= 0) f.riser_heights.push_back(float(zs.front() - zl));
    for (std::size_t n = 0; n < T; ++n) {
      if (n > 0) f.riser_heights.push_back(float(zs[n] - zs[n - 1]));
      nosing(front[n], wmin[n], wmax[n], zs[n]);
      f.tread_depths.push_back(float(n + 1 < T ? front[n + 1] - front[n] : back[n] - front[n]));
    }
    if (f.upper_landing >= 0) {
      f.riser_heights.push_back(float(zu - zs.back()));
      nosing(back.back(), wmin.back(), wmax.back(), zu);
    }
    f.step_count = std::int32_t(f.riser_heights.size());
    std::vector<double> widths;
    for (std::size_t n = 0; n < T; ++n) widths.push_back(wmax[n] - wmin[n]);
    f.width = float(median_of(widths));
    f.direction[0] = float(ux);
    f.direction[1] = float(uy);
    f.direction[2] = 0;
    for (float r : f.riser_heights) f.rise += r;
    double u_first = front.front(), u_last = f.upper_landing >= 0 ? back.back() : front.back();
    f.run = float(u_last - u_first);
    result.flights.push_back(std::move(f));
  }
  report(progress, 1.0, "stairs");
  return result;
}

}  // namespace asiswalk::env
