#pragma once
// A12 (method §4.3.6): the local terrain surface P, a least-squares plane of the
// walk-surface points W_k near a point, and the heel-to-toe contact transition: when
// the stance toe p_t^st(phi) is below P, the contact point p_c becomes the toe.
//
// The plane is z = a x + b y + c fitted by least squares in z (walk surfaces are near
// horizontal) to the points within `radius` in plan and `height_band` vertically of
// the query point, in double, centred on their centroid.
#include <Eigen/Core>
#include <cstddef>

#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct ContactPlaneOptions {
  double radius = 0.10;       // metres, plan radius of the neighbourhood (> 0)
  double height_band = 0.10;  // metres, |z - query z| limit of the neighbourhood (> 0)
  std::size_t min_points = 3; // fewer neighbours (or collinear ones): found = false
};

struct ContactPlane {
  bool found = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // centroid of the neighbours, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // unit, z > 0
  std::size_t point_count = 0;
  double rms_residual = 0.0;  // metres, vertical
  double slope_deg = 0.0;     // angle of the normal from vertical
  // Signed distance of p above the plane along its normal (metres).
  double height_above(const Eigen::Vector3d& p) const { return normal.dot(p - point); }
};

// walk_surface: (N, 3) float32 points; query: metres. Throws ParameterError on a
// non-finite query or bad options.
ContactPlane fit_contact_plane(ConstPoints walk_surface, const Eigen::Vector3d& query,
                               const ContactPlaneOptions& options = {});

struct ContactTransitionOptions {
  double tolerance = 0.0;  // metres: the toe counts as touching when height_above < tolerance
};

struct ContactTransitionResult {
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  // p_c after the test
  bool switched_to_toe = false;                       // p_c = toe in this call
  double toe_height = 0.0;                            // toe height above P, metres
};

// p_c stays `contact` unless plane.found and the toe is below the plane.
ContactTransitionResult update_contact_point(const Eigen::Vector3d& contact,
                                             const Eigen::Vector3d& toe,
                                             const ContactPlane& plane,
                                             const ContactTransitionOptions& options = {});

}  // namespace asiswalk::gait
