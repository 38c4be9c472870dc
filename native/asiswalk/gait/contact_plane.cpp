#include "asiswalk/gait/contact_plane.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

ContactPlane fit_contact_plane(ConstPoints w, const Eigen::Vector3d& q,
                               const ContactPlaneOptions& o) {
  if (!q.allFinite()) throw ParameterError("query", "is not finite");
  if (!(o.radius > 0.0) || !std::isfinite(o.radius))
    throw ParameterError("radius", "must be a finite distance > 0");
  if (!(o.height_band > 0.0) || !std::isfinite(o.height_band))
    throw ParameterError("height_band", "must be a finite distance > 0");
  if (w.count > 0 && w.data == nullptr) throw ParameterError("walk_surface", "has no data");
  const double r2 = o.radius * o.radius;
  auto inside = [&](const float* p) {
    const double dx = p[0] - q.x(), dy = p[1] - q.y(), dz = p[2] - q.z();
    return dx * dx + dy * dy <= r2 && std::abs(dz) <= o.height_band;
  };
  ContactPlane plane;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < w.count; ++i) {
    const float* p = w[i];
    if (!inside(p)) continue;
    sum += Eigen::Vector3d(p[0], p[1], p[2]);
    ++n;
  }
  plane.point_count = n;
  if (n < std::max<std::size_t>(o.min_points, 3)) return plane;
  const Eigen::Vector3d c = sum / static_cast<double>(n);
  // Normal equations of z - cz = a (x - cx) + b (y - cy) (the centred constant is 0).
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < w.count; ++i) {
    const float* p = w[i];
    if (!inside(p)) continue;
    const double dx = p[0] - c.x(), dy = p[1] - c.y(), dz = p[2] - c.z();
    A(0, 0) += dx * dx; A(0, 1) += dx * dy; A(1, 1) += dy * dy;
    rhs(0) += dx * dz; rhs(1) += dy * dz;
  }
  A(1, 0) = A(0, 1);
  const double det = A.determinant(), scale = A.trace();
  if (!(scale > 0.0) || std::abs(det) <= 1e-12 * scale * scale) return plane;  // collinear
  const Eigen::Vector2d ab = A.inverse() * rhs;
  double ss = 0.0;
  for (std::size_t i = 0; i < w.count; ++i) {
    const float* p = w[i];
    if (!inside(p)) continue;
    const double e = (p[2] - c.z()) - ab(0) * (p[0] - c.x()) - ab(1) * (p[1] - c.y());
    ss += e * e;
  }
  plane.found = true;
  plane.point = c;
  plane.normal = Eigen::Vector3d(-ab(0), -ab(1), 1.0).normalized();
  plane.rms_residual = std::sqrt(ss / static_cast<double>(n));
  plane.slope_deg = rad_to_deg(std::acos(std::clamp(plane.normal.z(), -1.0, 1.0)));
  return plane;
}

ContactTransitionResult update_contact_point(const Eigen::Vector3d& contact,
                                             const Eigen::Vector3d& toe,
                                             const ContactPlane& plane,
                                             const ContactTransitionOptions& o) {
  if (!contact.allFinite()) throw ParameterError("contact", "is not finite");
  if (!toe.allFinite()) throw ParameterError("toe", "is not finite");
  require_finite(o.tolerance, "tolerance");
  ContactTransitionResult r;
  r.contact = contact;
  if (!plane.found) return r;
  r.toe_height = plane.height_above(toe);
  if (r.toe_height < o.tolerance) {
    r.contact = toe;
    r.switched_to_toe = true;
  }
  return r;
}

}  // namespace asiswalk::gait
