#pragma once
// A10 (method §4.3.4): interpolate the stance and swing foot elevation angles
// theta_E^st(phi), theta_E^sw(phi) of one step by cubic splines.
//
// Elevation angle: angle between the sole and the vertical axis l_z (radians; pi/2 =
// sole horizontal). Knots and end conditions, as the section gives them:
//   stance: theta(0) = current DHM stance angle, theta(0.2 i) = flat angle (i = 1..4),
//           theta(1) = flat angle at 1; slopes at 0 and 1 = flat angular velocities.
//   swing:  theta(0) = current DHM swing angle, theta(phi_min) and theta(0.6) = flat
//           angles, theta(1) = flat angle at 1 (pi/2 on stairs: sole parallel to the
//           tread at contact); slopes at 0 and 1 = flat angular velocities.
//   phi_min = argmin of the flat swing angle over phi in [0.1, 0.5] (first minimum
//   among the samples).
// Angular velocities: least-squares line over phi in [0.9, 1.0] for phi = 1 (the
// paper); for phi = 0 the paper names no interval, and we read it as the mirror
// window [0, 0.1]. The window width is an option.
#include <cstddef>
#include <vector>

#include "asiswalk/gait/cubic_spline.hpp"
#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct ElevationAngleOptions {
  double velocity_window = 0.1;   // phase width of the line-fit windows [0,w] and [1-w,1]; (0, 0.5]
  double min_search_begin = 0.1;  // phi_min search interval start (paper 0.1)
  double min_search_end = 0.5;    // phi_min search interval end (paper 0.5)
  double swing_knot = 0.6;        // phi_2^sw (paper 0.6), must exceed min_search_end
  bool on_stairs = false;         // replace the swing end angle by stairs_contact_angle_deg
  double stairs_contact_angle_deg = 90.0;  // degrees; paper pi/2 (sole horizontal)
};

struct ElevationAngleResult {
  std::vector<double> stance;  // N, theta_E^st at the input phases, radians
  std::vector<double> swing;   // N, theta_E^sw at the input phases, radians
  double phi_min = 0.0;        // phi_1^sw
  // The flat angular velocities used as end slopes, radians per unit phase.
  double stance_start_velocity = 0.0, stance_end_velocity = 0.0;
  double swing_start_velocity = 0.0, swing_end_velocity = 0.0;
  CubicSpline stance_spline, swing_spline;  // to evaluate at other phases
};

// phases: N (strictly increasing, 0 .. 1); stance_flat, swing_flat: N flat-walk
// elevation angles (radians); stance_current, swing_current: the DHM's current
// angles (radians). Throws ParameterError on bad grids, non-finite values, options
// out of range or too few samples in a line-fit window.
ElevationAngleResult interpolate_elevation_angles(ConstDoubles phases, ConstDoubles stance_flat,
                                                  ConstDoubles swing_flat, double stance_current,
                                                  double swing_current,
                                                  const ElevationAngleOptions& options = {});

}  // namespace asiswalk::gait
