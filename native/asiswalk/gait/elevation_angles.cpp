#include "asiswalk/gait/elevation_angles.hpp"

#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

ElevationAngleResult interpolate_elevation_angles(ConstDoubles phases, ConstDoubles stance_flat,
                                                  ConstDoubles swing_flat, double stance_current,
                                                  double swing_current,
                                                  const ElevationAngleOptions& o) {
  require_phase_grid(phases, "phases", 4);
  const std::size_t n = phases.size;
  if (std::abs(phases[0]) > 1e-12 || std::abs(phases[n - 1] - 1.0) > 1e-12)
    throw ParameterError("phases", "must start at 0 and end at 1");
  if (stance_flat.size != n) throw ParameterError("stance_flat", "needs one angle per phase");
  if (swing_flat.size != n) throw ParameterError("swing_flat", "needs one angle per phase");
  require_finite(stance_flat, "stance_flat");
  require_finite(swing_flat, "swing_flat");
  require_finite(stance_current, "stance_current");
  require_finite(swing_current, "swing_current");
  if (!(o.velocity_window > 0.0 && o.velocity_window <= 0.5))
    throw ParameterError("velocity_window", "must be in (0, 0.5]");
  if (!(o.min_search_begin > 0.0 && o.min_search_begin < o.min_search_end &&
        o.min_search_end < o.swing_knot && o.swing_knot < 1.0))
    throw ParameterError("min_search_begin",
                         "needs 0 < min_search_begin < min_search_end < swing_knot < 1");
  require_finite(o.stairs_contact_angle_deg, "stairs_contact_angle_deg");

  ElevationAngleResult r;
  const double w = o.velocity_window;
  r.stance_start_velocity = local_line_slope(phases, stance_flat.data, 1, 0, 0.0, w, "stance_flat");
  r.stance_end_velocity = local_line_slope(phases, stance_flat.data, 1, 0, 1.0 - w, 1.0, "stance_flat");
  r.swing_start_velocity = local_line_slope(phases, swing_flat.data, 1, 0, 0.0, w, "swing_flat");
  r.swing_end_velocity = local_line_slope(phases, swing_flat.data, 1, 0, 1.0 - w, 1.0, "swing_flat");

  // phi_min: first sample minimum of the flat swing angle in [begin, end].
  bool found = false;
  double best = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (phases[i] < o.min_search_begin - 1e-12 || phases[i] > o.min_search_end + 1e-12) continue;
    if (!found || swing_flat[i] < best) {
      best = swing_flat[i];
      r.phi_min = phases[i];
      found = true;
    }
  }
  if (!found)
    throw ParameterError("phases", "no sample in the phi_min search interval [" +
                                       std::to_string(o.min_search_begin) + ", " +
                                       std::to_string(o.min_search_end) + "]");

  auto flat_at = [&](ConstDoubles v, double p) { return interpolate_linear(phases, v.data, 1, 0, p); };
  {
    const double k[6] = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
    double v[6] = {stance_current, 0, 0, 0, 0, stance_flat[n - 1]};
    for (int i = 1; i <= 4; ++i) v[i] = flat_at(stance_flat, k[i]);
    r.stance_spline = fit_cubic_spline(ConstDoubles(k, 6), ConstDoubles(v, 6),
                                       {SplineEnd::clamped(r.stance_start_velocity),
                                        SplineEnd::clamped(r.stance_end_velocity)});
  }
  {
    const double end = o.on_stairs ? deg_to_rad(o.stairs_contact_angle_deg) : swing_flat[n - 1];
    const double k[4] = {0.0, r.phi_min, o.swing_knot, 1.0};
    const double v[4] = {swing_current, flat_at(swing_flat, r.phi_min),
                         flat_at(swing_flat, o.swing_knot), end};
    r.swing_spline = fit_cubic_spline(ConstDoubles(k, 4), ConstDoubles(v, 4),
                                      {SplineEnd::clamped(r.swing_start_velocity),
                                       SplineEnd::clamped(r.swing_end_velocity)});
  }
  r.stance.resize(n);
  r.swing.resize(n);
  evaluate_cubic_spline(r.stance_spline, phases, r.stance.data());
  evaluate_cubic_spline(r.swing_spline, phases, r.swing.data());
  return r;
}

}  // namespace asiswalk::gait
