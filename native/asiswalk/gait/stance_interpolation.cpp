#include "asiswalk/gait/stance_interpolation.hpp"

#include <cmath>

#include "asiswalk/error.hpp"
#include "asiswalk/gait/cubic_spline.hpp"

namespace asiswalk::gait {

StanceInterpolationResult interpolate_stance_angles(ConstDoubles phases, ConstDoubles reference,
                                                    std::size_t j, ConstDoubles start_angles,
                                                    ConstDoubles end_angles,
                                                    const StanceInterpolationOptions& o) {
  require_phase_grid(phases, "phases", 4);
  const std::size_t n = phases.size;
  if (std::abs(phases[0]) > 1e-12 || std::abs(phases[n - 1] - 1.0) > 1e-12)
    throw ParameterError("phases", "must start at 0 and end at 1");
  if (j == 0) throw ParameterError("joint_count", "must be >= 1");
  if (reference.size != n * j)
    throw ParameterError("reference", "expected shape (N, joint_count) with N = phases");
  require_finite(reference, "reference");
  if (start_angles.size != 0 && start_angles.size != j)
    throw ParameterError("start_angles", "needs joint_count angles or none");
  if (end_angles.size != 0 && end_angles.size != j)
    throw ParameterError("end_angles", "needs joint_count angles or none");
  require_finite(start_angles, "start_angles");
  require_finite(end_angles, "end_angles");
  const auto& rp = o.reference_phases;
  if (!(rp[0] > 0.0 && rp[0] < rp[1] && rp[1] < rp[2] && rp[2] < 1.0))
    throw ParameterError("reference_phases", "must be strictly increasing inside (0, 1)");
  if (!(o.velocity_window > 0.0 && o.velocity_window <= 0.5))
    throw ParameterError("velocity_window", "must be in (0, 0.5]");

  StanceInterpolationResult r;
  r.angles.resize(n * j);
  r.start_velocity.assign(j, 0.0);
  r.end_velocity.assign(j, 0.0);
  const double knots[5] = {0.0, rp[0], rp[1], rp[2], 1.0};
  std::vector<double> column(n);
  for (std::size_t c = 0; c < j; ++c) {
    double v[5];
    v[0] = start_angles.size ? start_angles[c] : reference[c];
    for (int k = 1; k <= 3; ++k) v[k] = interpolate_linear(phases, reference.data, j, c, knots[k]);
    v[4] = end_angles.size ? end_angles[c] : reference[(n - 1) * j + c];
    CubicSplineOptions so;
    if (o.clamped_ends) {
      const double w = o.velocity_window;
      r.start_velocity[c] = local_line_slope(phases, reference.data, j, c, 0.0, w, "reference");
      r.end_velocity[c] = local_line_slope(phases, reference.data, j, c, 1.0 - w, 1.0, "reference");
      so.start = SplineEnd::clamped(r.start_velocity[c]);
      so.end = SplineEnd::clamped(r.end_velocity[c]);
    }
    auto s = fit_cubic_spline(ConstDoubles(knots, 5), ConstDoubles(v, 5), so);
    evaluate_cubic_spline(s, phases, column.data());
    for (std::size_t i = 0; i < n; ++i) r.angles[i * j + c] = column[i];
  }
  return r;
}

}  // namespace asiswalk::gait
