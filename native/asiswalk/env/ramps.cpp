#include "asiswalk/env/ramps.hpp"
#include "asiswalk/env/surface_members.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "asiswalk/env/plane_fit.hpp"
#include "asiswalk/error.hpp"

namespace asiswalk::env {

namespace {

constexpr double kPi = 3.14159265358979323846;

double percentile(std::vector<double> v, double f) {
  if (v.empty()) return 0;
  std::size_t k = std::min(v.size() - 1, std::size_t(f * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

struct CellSums {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, yy = 0, xz = 0, yz = 0;
  void add(const CellSums& o) {
    n += o.n; x += o.x; y += o.y; z += o.z; xx += o.xx; xy += o.xy; yy += o.yy;
    xz += o.xz; yz += o.yz;
  }
};

}  // namespace

void validate(const RampOptions& o) {
  auto bad = [](const char* f, const std::string& why) {
    throw ParameterError(std::string("RampOptions.") + f, why);
  };
  if (!(o.min_slope_deg >= 0.1f && o.min_slope_deg <= 30)) bad("min_slope_deg", "must be in [0.1, 30]");
  if (!(o.max_slope_deg > o.min_slope_deg && o.max_slope_deg <= 45))
    bad("max_slope_deg", "must be in (min_slope_deg, 45]");
  if (!(o.cell_size >= 0.01f && o.cell_size <= 2)) bad("cell_size", "must be in [0.01, 2] m");
  if (!(o.window >= o.cell_size && o.window <= 5)) bad("window", "must be in [cell_size, 5] m");
  if (!(o.min_area >= 0 && std::isfinite(o.min_area))) bad("min_area", "must be >= 0 m²");
  if (!(o.landing_search > 0.05f && o.landing_search <= 10))
    bad("landing_search", "must be in (0.05, 10] m");
  if (!(o.wall_band_max > 0 && o.wall_band_max <= 5)) bad("wall_band_max", "must be in (0, 5] m");
  if (!(o.wall_band_min >= 0 && o.wall_band_min < o.wall_band_max))
    bad("wall_band_min", "must be in [0, wall_band_max)");
}

RampsResult detect_ramps(const float* points, std::size_t count,
                         const std::int32_t* point_surface, std::int32_t surface_count,
                         const RampOptions& o, Progress* progress) {
  validate(o);
  auto members = surface_members(points, point_surface, count, surface_count);
  RampsResult result;
  const double tan_min = std::tan(o.min_slope_deg * kPi / 180.0);
  const double tan_max = std::tan(o.max_slope_deg * kPi / 180.0);
  const float cell = o.cell_size;
  const int w = std::max(1, int(std::lround(o.window / cell)));
  for (std::int32_t k = 0; k < surface_count; ++k) {
    report(progress, double(k) / std::max(1, surface_count), "ramps");
    const auto& idx = members[k];
    if (idx.size() < 30) continue;
    double xmin = 1e30, ymin = 1e30, xmax = -1e30, ymax = -1e30, cx = 0, cy = 0, cz = 0;
    for (auto i : idx) {
      const float* p = points + 3 * i;
      xmin = std::min<double>(xmin, p[0]); xmax = std::max<double>(xmax, p[0]);
      ymin = std::min<double>(ymin, p[1]); ymax = std::max<double>(ymax, p[1]);
      cx += p[0]; cy += p[1]; cz += p[2];
    }
    cx /= idx.size(); cy /= idx.size(); cz /= idx.size();
    const int nx = int((xmax - xmin) / cell) + 1, ny = int((ymax - ymin) / cell) + 1;
    if (double(nx) * ny > 2e8)
      throw ParameterError("RampOptions.cell_size", "surface " + std::to_string(k) +
                                                        " would need too large a grid");
    auto cell_of = [&](const float* p) {
      int x = std::min(nx - 1, int((p[0] - xmin) / cell));
      int y = std::min(ny - 1, int((p[1] - ymin) / cell));
      return y * nx + x;
    };
    std::vector<CellSums> sums(std::size_t(nx) * ny);
    for (auto i : idx) {
      const float* p = points + 3 * i;
      double x = p[0] - cx, y = p[1] - cy, z = p[2] - cz;
      CellSums& s = sums[cell_of(p)];
      s.n += 1; s.x += x; s.y += y; s.z += z; s.xx += x * x; s.xy += x * y; s.yy += y * y;
      s.xz += x * z; s.yz += y * z;
    }
    // Local slope: least-squares z = a x + b y + c over the window around each cell.
    std::vector<std::uint8_t> sloped(sums.size(), 0);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (sums[y * nx + x].n == 0) continue;
        CellSums s;
        for (int v = std::max(0, y - w); v <= std::min(ny - 1, y + w); ++v)
          for (int u = std::max(0, x - w); u <= std::min(nx - 1, x + w); ++u) s.add(sums[v * nx + u]);
        if (s.n < 10) continue;
        Eigen::Matrix3d A;
        A << s.xx, s.xy, s.x, s.xy, s.yy, s.y, s.x, s.y, s.n;
        Eigen::Vector3d b(s.xz, s.yz, s.z);
        Eigen::Vector3d sol = A.ldlt().solve(b);
        if (!sol.allFinite()) continue;
        double g = std::hypot(sol(0), sol(1));
        // Degenerate (collinear) windows give no slope.
        if (std::abs(A.determinant()) < 1e-12) continue;
        if (g > tan_min && g <= tan_max) sloped[y * nx + x] = 1;
      }
    // Sloped regions (8-connected).
    std::vector<int> comp(sums.size(), -1);
    int ncomp = 0;
    std::vector<std::vector<int>> regions;
    for (int c = 0; c < nx * ny; ++c) {
      if (!sloped[c] || comp[c] >= 0) continue;
      std::vector<int> region, stack{c};
      comp[c] = ncomp;
      while (!stack.empty()) {
        int a = stack.back();
        stack.pop_back();
        region.push_back(a);
        int ax = a % nx, ay = a / nx;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            int u = ax + dx, v = ay + dy;
            if (u < 0 || v < 0 || u >= nx || v >= ny) continue;
            int n = v * nx + u;
            if (sloped[n] && comp[n] < 0) {
              comp[n] = ncomp;
              stack.push_back(n);
            }
          }
      }
      ++ncomp;
      regions.push_back(std::move(region));
    }
    for (int r = 0; r < ncomp; ++r) {
      const auto& region = regions[r];
      if (double(region.size()) * cell * cell < o.min_area) continue;
      // Interior cells: no cell of the surface within the window that is not in the region.
      std::vector<std::int32_t> all, interior;
      std::vector<std::uint8_t> inside(sums.size(), 0);
      for (int c : region) inside[c] = 1;
      for (int c : region) {
        int x = c % nx, y = c / nx;
        bool clean = true;
        for (int v = std::max(0, y - w); v <= std::min(ny - 1, y + w) && clean; ++v)
          for (int u = std::max(0, x - w); u <= std::min(nx - 1, x + w); ++u)
            if (sums[v * nx + u].n > 0 && comp[v * nx + u] != r) {
              clean = false;
              break;
            }
        inside[c] = clean ? 2 : 1;
      }
      for (auto i : idx) {
        std::uint8_t f = inside[cell_of(points + 3 * i)];
        if (f) all.push_back(i);
        if (f == 2) interior.push_back(i);
      }
      PlaneFit fit = fit_plane(points, interior.size() >= 20 ? interior : all);
      double g = std::hypot(fit.normal.x(), fit.normal.y()) / fit.normal.z();
      if (!(g > tan_min && g <= tan_max)) continue;
      Ramp ramp;
      ramp.surface = k;
      ramp.angle_deg = float(std::atan(g) * 180.0 / kPi);
      double ux = -fit.normal.x(), uy = -fit.normal.y(), un = std::hypot(ux, uy);
      ux /= un;
      uy /= un;
      const double wx = -uy, wy = ux;
      const double ox = fit.centroid.x(), oy = fit.centroid.y(), oz = fit.centroid.z();
      auto U = [&](const float* p) { return (p[0] - ox) * ux + (p[1] - oy) * uy; };
      auto W = [&](const float* p) { return (p[0] - ox) * wx + (p[1] - oy) * wy; };
      std::vector<double> us, ws;
      for (auto i : all) {
        us.push_back(U(points + 3 * i));
        ws.push_back(W(points + 3 * i));
      }
      double u_lo = percentile(us, 0.005), u_hi = percentile(us, 0.995);
      double w_lo = percentile(ws, 0.005), w_hi = percentile(ws, 0.995);
      double w_mid = 0.5 * (w_lo + w_hi);
      // Landings: level points just beyond each end, across the ramp's width.
      auto landing = [&](double a, double b, double z_expect, float* z_out) {
        int best = -1;
        std::size_t best_n = 0;
        for (int s = 0; s < surface_count; ++s) {
          std::vector<double> z;
          for (auto i : members[s]) {
            const float* p = points + 3 * i;
            if (s == k && inside[cell_of(p)]) continue;
            double u = U(p), wv = W(p);
            if (u < a || u > b || wv < w_lo + 0.05 || wv > w_hi - 0.05) continue;
            if (std::abs(p[2] - z_expect) > 0.15 + o.landing_search * g) continue;
            z.push_back(p[2]);
          }
          if (z.size() >= 10 && z.size() > best_n) {
            best_n = z.size();
            best = s;
            *z_out = float(percentile(z, 0.5));
          }
        }
        return best;
      };
      double z_lo_plane = oz + g * u_lo, z_hi_plane = oz + g * u_hi;
      ramp.lower_landing = landing(u_lo - o.landing_search, u_lo - 0.05, z_lo_plane,
                                   &ramp.lower_landing_z);
      ramp.upper_landing = landing(u_hi + 0.05, u_hi + o.landing_search, z_hi_plane,
                                   &ramp.upper_landing_z);
      double z0 = ramp.lower_landing >= 0 ? ramp.lower_landing_z : z_lo_plane;
      double z1 = ramp.upper_landing >= 0 ? ramp.upper_landing_z : z_hi_plane;
      ramp.rise = float(z1 - z0);
      ramp.run = float(ramp.rise / g);
      ramp.length = float(std::hypot(double(ramp.run), double(ramp.rise)));
      double u_foot = (z0 - oz) / g, u_head = (z1 - oz) / g;
      auto put = [&](float* out, double u, double z) {
        out[0] = float(ox + u * ux + w_mid * wx);
        out[1] = float(oy + u * uy + w_mid * wy);
        out[2] = float(z);
      };
      put(ramp.foot, u_foot, z0);
      put(ramp.head, u_head, z1);
      ramp.direction[0] = float(ux);
      ramp.direction[1] = float(uy);
      ramp.direction[2] = 0;
      // Clear width: nearest wall points either side of the middle half of the ramp.
      const double m0 = u_foot + 0.25 * (u_head - u_foot), m1 = u_foot + 0.75 * (u_head - u_foot);
      std::vector<double> left, right;
      for (std::size_t i = 0; i < count; ++i) {
        const float* p = points + 3 * i;
        if (point_surface[i] >= 0 || !std::isfinite(p[0] + p[1] + p[2])) continue;
        double u = U(p);
        if (u < m0 || u > m1) continue;
        double h = p[2] - (oz + g * u);
        if (h < o.wall_band_min || h > o.wall_band_max) continue;
        double wv = W(p);
        if (wv < w_mid && wv > w_lo - 0.5) left.push_back(wv);
        if (wv >= w_mid && wv < w_hi + 0.5) right.push_back(wv);
      }
      double lo = left.size() >= 5 ? percentile(left, 0.95) : w_lo;
      double hi = right.size() >= 5 ? percentile(right, 0.05) : w_hi;
      ramp.width = float(hi - lo);
      ramp.points = std::move(all);
      result.ramps.push_back(std::move(ramp));
    }
  }
  report(progress, 1.0, "ramps");
  return result;
}

}  // namespace asiswalk::env
