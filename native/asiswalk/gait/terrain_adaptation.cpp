#include "asiswalk/gait/terrain_adaptation.hpp"

#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

namespace {

// Writes phi'(phi) and z'(phi) for one trajectory; returns the number of clamped phases.
template <class Offset>
std::size_t adapt_one(ConstDoubles phases, ConstDoubles traj, double fx, double fy,
                      const Offset& offset, bool remap_height, double* out, double* remapped) {
  const std::size_t n = phases.size;
  auto y = [&](std::size_t i) { return traj[3 * i] * fx + traj[3 * i + 1] * fy; };
  const double y0 = y(0), advance = y(n - 1) - y0;
  const double z0 = traj[2];
  std::size_t clamped = 0, hint = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double p = (y(i) - y0) / advance;  // y' = y, so phi' uses the input y
    if (p < 0.0 || p > 1.0) {
      ++clamped;
      p = p < 0.0 ? 0.0 : 1.0;
    }
    remapped[i] = p;
    const double z_at =
        remap_height ? interpolate_linear(phases, traj.data, 3, 2, p, &hint) : traj[3 * i + 2];
    out[3 * i] = traj[3 * i];
    out[3 * i + 1] = traj[3 * i + 1];
    out[3 * i + 2] = z0 + (z_at - z0) + offset(p);  // z(0) + d(phi') + g(phi')
  }
  return clamped;
}

}  // namespace

TerrainAdaptationResult adapt_to_terrain(ConstDoubles phases, ConstDoubles pelvis,
                                         ConstDoubles ankle, double terrain_height,
                                         const TerrainAdaptationOptions& options) {
  require_phase_grid(phases, "phases", 2);
  const std::size_t n = phases.size;
  if (std::abs(phases[0]) > 1e-12 || std::abs(phases[n - 1] - 1.0) > 1e-12)
    throw ParameterError("phases", "must start at 0 and end at 1");
  if (pelvis.size != 3 * n) throw ParameterError("pelvis", "expected shape (N, 3) with N = phases");
  if (ankle.size != 3 * n) throw ParameterError("ankle", "expected shape (N, 3) with N = phases");
  require_finite(pelvis, "pelvis");
  require_finite(ankle, "ankle");
  require_finite(terrain_height, "terrain_height");
  require_finite(options.ankle_start_velocity, "ankle_start_velocity");
  const double fnorm = std::hypot(options.forward[0], options.forward[1]);
  if (!(fnorm > 1e-12) || !std::isfinite(fnorm))
    throw ParameterError("forward", "must be a finite, non-zero horizontal direction");
  const double fx = options.forward[0] / fnorm, fy = options.forward[1] / fnorm;

  const double v1 = options.ankle_start_velocity;
  const double v2 = std::isnan(options.ankle_end_velocity) ? terrain_height
                                                           : options.ankle_end_velocity;
  require_finite(v2, "ankle_end_velocity");

  auto adv = [&](ConstDoubles t) {
    return (t[3 * (n - 1)] * fx + t[3 * (n - 1) + 1] * fy) - (t[0] * fx + t[1] * fy);
  };
  const double pelvis_advance = adv(pelvis), ankle_advance = adv(ankle);
  if (std::abs(ankle_advance) < 1e-9)
    throw ParameterError("ankle", "does not advance along the locomotion direction "
                                  "(y_A(1) == y_A(0)): Eqs. 3-4 divide by it");
  if (std::abs(pelvis_advance) < 1e-9)
    throw ParameterError("pelvis", "does not advance along the locomotion direction "
                                   "(y_P(1) == y_P(0)): Eq. 2 divides by it");

  TerrainAdaptationResult r;
  r.pelvis.resize(3 * n);
  r.ankle.resize(3 * n);
  r.pelvis_remapped_phase.resize(n);
  r.ankle_remapped_phase.resize(n);
  r.pelvis_rise = pelvis_height_offset(1.0, pelvis_advance, ankle_advance, terrain_height);
  r.clamped_phases += adapt_one(
      phases, pelvis, fx, fy,
      [&](double p) {
        return pelvis_height_offset(p, pelvis_advance, ankle_advance, terrain_height);
      },
      options.remap_reference_height, r.pelvis.data(), r.pelvis_remapped_phase.data());
  r.clamped_phases += adapt_one(
      phases, ankle, fx, fy,
      [&](double p) { return ankle_height_offset(p, terrain_height, v1, v2); },
      options.remap_reference_height, r.ankle.data(),
      r.ankle_remapped_phase.data());
  return r;
}

}  // namespace asiswalk::gait
