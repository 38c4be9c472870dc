#pragma once
// A9 (method §4.3.3): adapt the virtual flat step's pelvis trajectory f_P(phi) and
// swing-ankle trajectory f_A(phi) to the terrain height change h_t of the step.
//
// Eqs. 2-5, exactly as written:
//   x' = x, y' = y (plan unchanged)
//   z'_P(phi) = z_P(0) + d_P(phi'_P) + g_P(phi'_P),  phi'_P = (y'_P(phi) - y'_P(0)) / (y_P(1) - y_P(0))
//   z'_A(phi) = z_A(0) + d_A(phi'_A) + g_A(phi'_A),  phi'_A = (y'_A(phi) - y'_A(0)) / (y_A(1) - y_A(0))
//   d(phi') = z(phi') - z(0)          (z evaluated at the remapped phase phi')
//   g_P(phi') = (y_P(1) - y_P(0)) / (y_A(1) - y_A(0)) * h_t * phi'                 (Eq. 4, linear)
//   g_A(phi') = (v1 + v2 - 2 h_t) phi'^3 + (-2 v1 - v2 + 3 h_t) phi'^2 + v1 phi'   (Eq. 5, cubic)
//              g_A(0)=0, g_A(1)=h_t, g_A'(0)=v1, g_A'(1)=v2; the paper sets v1=0, v2=h_t.
//
// Frame: the paper's y is the locomotion direction of the step. Here "y" of a point p
// is its coordinate along `forward` (a horizontal unit vector, the step's locomotion
// vector v): y(p) = p.x * forward.x + p.y * forward.y. With forward = (0, 1) that is
// the paper's local step frame (x lateral, y forward, z up). Only z changes, so the
// trajectories may be given in world coordinates.
//
// Trajectories are sampled at `phases` (strictly increasing, first 0, last 1), one
// (x, y, z) row per phase, metres. z_P(phi'), z_A(phi') between samples are linear
// interpolations of the samples; phi' outside [0, 1] (a trajectory that moves back
// along `forward`) is clamped and counted in the result.
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct TerrainAdaptationOptions {
  double ankle_start_velocity = 0.0;  // v_A1, metres per unit phase; paper: 0
  // v_A2, metres per unit phase; NaN (default) means h_t, the paper's choice
  double ankle_end_velocity = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> forward{0.0, 1.0};  // locomotion direction in plan (normalised here)
  // true (default, Eqs. 2-3 as printed): d(phi') = z(phi') - z(0), the reference height
  // read at the remapped phase. false: d = z(phi) - z(0) in time and only g(phi') uses the
  // remapped phase, so that h_t = 0 returns the input unchanged (phi' != phi otherwise
  // warps the reference's own vertical motion: see docs/gait_synthesis.md).
  bool remap_reference_height = true;
};

struct TerrainAdaptationResult {
  std::vector<double> pelvis;  // N x 3, f'_P(phi)
  std::vector<double> ankle;   // N x 3, f'_A(phi)
  std::vector<double> pelvis_remapped_phase;  // N, phi'_P
  std::vector<double> ankle_remapped_phase;   // N, phi'_A
  double pelvis_rise = 0.0;    // g_P(1) = (y_P(1)-y_P(0)) / (y_A(1)-y_A(0)) * h_t, metres
  std::size_t clamped_phases = 0;  // samples whose phi' left [0, 1] and was clamped
};

// g_P(phi') of Eq. 4.
inline double pelvis_height_offset(double phi, double pelvis_advance, double ankle_advance,
                                   double terrain_height) {
  return pelvis_advance / ankle_advance * terrain_height * phi;
}

// g_A(phi') of Eq. 5.
inline double ankle_height_offset(double phi, double terrain_height, double v1, double v2) {
  const double h = terrain_height;
  return ((v1 + v2 - 2.0 * h) * phi + (-2.0 * v1 - v2 + 3.0 * h)) * phi * phi + v1 * phi;
}

// phases: N; pelvis, ankle: N x 3 (metres); terrain_height h_t (metres, up positive).
// Throws ParameterError on a bad grid, non-finite values, or a trajectory that does
// not advance along `forward` (y(1) == y(0)).
TerrainAdaptationResult adapt_to_terrain(ConstDoubles phases, ConstDoubles pelvis,
                                         ConstDoubles ankle, double terrain_height,
                                         const TerrainAdaptationOptions& options = {});

}  // namespace asiswalk::gait
