#include "asiswalk/gait/nosing_avoidance.hpp"

#include <algorithm>
#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

namespace {

// Second-order one-sided derivative at the last sample (exact for quadratics).
double end_derivative(ConstDoubles x, ConstDoubles y) {
  const std::size_t n = x.size;
  if (n == 2) return (y[1] - y[0]) / (x[1] - x[0]);
  const double x0 = x[n - 3], x1 = x[n - 2], x2 = x[n - 1];
  const double h1 = x1 - x0, h2 = x2 - x1;
  // derivative at x2 of the parabola through the three points
  return y[n - 3] * (h2 / (h1 * (h1 + h2))) - y[n - 2] * ((h1 + h2) / (h1 * h2)) +
         y[n - 1] * ((h1 + 2 * h2) / (h2 * (h1 + h2)));
}

}  // namespace

NosingAvoidanceResult avoid_nosings(ConstDoubles phases, ConstDoubles ankle_height,
                                    ConstDoubles toe, ConstDoubles nosings,
                                    const NosingAvoidanceOptions& o) {
  require_phase_grid(phases, "phases", 2);
  const std::size_t n = phases.size;
  if (std::abs(phases[0]) > 1e-12 || std::abs(phases[n - 1] - 1.0) > 1e-12)
    throw ParameterError("phases", "must start at 0 and end at 1");
  if (ankle_height.size != n) throw ParameterError("ankle_height", "needs one height per phase");
  if (toe.size != 3 * n) throw ParameterError("toe", "expected shape (N, 3) with N = phases");
  if (nosings.size % 3 != 0) throw ParameterError("nosings", "expected shape (M, 3)");
  require_finite(ankle_height, "ankle_height");
  require_finite(toe, "toe");
  require_finite(nosings, "nosings");
  if (!(o.clearance >= 0.0) || !std::isfinite(o.clearance))
    throw ParameterError("clearance", "must be a finite distance >= 0");
  require_finite(o.start_velocity, "start_velocity");
  const double fn = std::hypot(o.forward[0], o.forward[1]);
  if (!(fn > 1e-12) || !std::isfinite(fn))
    throw ParameterError("forward", "must be a finite, non-zero horizontal direction");
  const double fx = o.forward[0] / fn, fy = o.forward[1] / fn;

  NosingAvoidanceResult r;
  r.ankle_height.assign(ankle_height.data, ankle_height.data + n);
  r.end_velocity = std::isnan(o.end_velocity) ? end_derivative(phases, ankle_height) : o.end_velocity;
  require_finite(r.end_velocity, "end_velocity");

  const std::size_t m = nosings.size / 3;
  for (std::size_t k = 0; k < m; ++k) {
    const double nx = nosings[3 * k], ny = nosings[3 * k + 1], nz = nosings[3 * k + 2];
    auto s = [&](std::size_t i) { return (toe[3 * i] - nx) * fx + (toe[3 * i + 1] - ny) * fy; };
    for (std::size_t i = 1; i < n; ++i) {
      const double s0 = s(i - 1), s1 = s(i);
      if (!(s0 < 0.0 && s1 >= 0.0)) continue;
      const double t = s0 / (s0 - s1);
      const double phase = phases[i - 1] + t * (phases[i] - phases[i - 1]);
      const double tz = toe[3 * (i - 1) + 2] + t * (toe[3 * i + 2] - toe[3 * (i - 1) + 2]);
      r.crossings.push_back({k, phase, tz, nz + o.clearance - tz});
      r.min_clearance_before = std::min(r.min_clearance_before, tz - nz);
      break;  // the first pass under this nosing
    }
  }
  std::sort(r.crossings.begin(), r.crossings.end(),
            [](const NosingCrossing& a, const NosingCrossing& b) {
              return a.phase < b.phase || (a.phase == b.phase && a.nosing < b.nosing);
            });
  bool penetrates = false;
  for (const auto& c : r.crossings) penetrates |= c.depth > 0.0;
  if (!penetrates) {
    r.min_clearance_after = r.min_clearance_before;
    return r;
  }

  // Knots: 0, the crossing phases strictly inside (0, 1) (merged when closer than
  // merge_phase, keeping the deepest), 1.
  std::vector<double> kx{0.0}, ky{ankle_height[0]};
  std::size_t hint = 0;
  for (const auto& c : r.crossings) {
    if (c.phase <= o.merge_phase || c.phase >= 1.0 - o.merge_phase) continue;
    const double lift = std::max(c.depth, 0.0);
    const double z = interpolate_linear(phases, ankle_height.data, 1, 0, c.phase, &hint) + lift;
    if (kx.size() > 1 && c.phase - kx.back() < o.merge_phase) {
      ky.back() = std::max(ky.back(), z);
      continue;
    }
    kx.push_back(c.phase);
    ky.push_back(z);
  }
  kx.push_back(1.0);
  ky.push_back(ankle_height[n - 1]);
  auto spline = fit_cubic_spline(kx, ky, {SplineEnd::clamped(o.start_velocity),
                                          SplineEnd::clamped(r.end_velocity)});
  evaluate_cubic_spline(spline, phases, r.ankle_height.data());
  r.corrected = true;

  // Clearance after: the toe shifts vertically with the ankle.
  r.min_clearance_after = std::numeric_limits<double>::infinity();
  hint = 0;
  for (const auto& c : r.crossings) {
    const double before = interpolate_linear(phases, ankle_height.data, 1, 0, c.phase, &hint);
    const double shift = spline(c.phase) - before;
    const double nz = nosings[3 * c.nosing + 2];
    r.min_clearance_after = std::min(r.min_clearance_after, c.toe_height + shift - nz);
  }
  return r;
}

}  // namespace asiswalk::gait
