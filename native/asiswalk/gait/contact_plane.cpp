#include "asiswalk/gait/contact_plane.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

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
  // One scan of W collects the neighbours; the fit then reads only those.
  const double r2 = o.radius * o.radius;
  std::vector<std::size_t> near;
  {  // float inclusion test (the points are float32): the scan is the block's cost
    const float qx = float(q.x()), qy = float(q.y()), qz = float(q.z());
    const float fr2 = float(r2), band = float(o.height_band);
    for (std::size_t i = 0; i < w.count; ++i) {
      const float* p = w[i];
      const float dx = p[0] - qx, dy = p[1] - qy, dz = p[2] - qz;
      if (dx * dx + dy * dy <= fr2 && std::abs(dz) <= band) near.push_back(i);
    }
  }
  ContactPlane plane;
  const std::size_t n = near.size();
  plane.point_count = n;
  if (n < std::max<std::size_t>(o.min_points, 3)) return plane;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i : near) c += Eigen::Vector3d(w[i][0], w[i][1], w[i][2]);
  c /= static_cast<double>(n);
  // Normal equations of z - cz = a (x - cx) + b (y - cy) (the centred constant is 0).
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (std::size_t i : near) {
    const float* p = w[i];
    const double dx = p[0] - c.x(), dy = p[1] - c.y(), dz = p[2] - c.z();
    A(0, 0) += dx * dx; A(0, 1) += dx * dy; A(1, 1) += dy * dy;
    rhs(0) += dx * dz; rhs(1) += dy * dz;
  }
  A(1, 0) = A(0, 1);
  const double det = A.determinant(), scale = A.trace();
  if (!(scale > 0.0) || std::abs(det) <= 1e-12 * scale * scale) return plane;  // collinear
  const Eigen::Vector2d ab = A.inverse() * rhs;
  double ss = 0.0;
  for (std::size_t i : near) {
    const float* p = w[i];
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
