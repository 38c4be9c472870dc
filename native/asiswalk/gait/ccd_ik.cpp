#include "asiswalk/gait/ccd_ik.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

namespace {

void check_chain(const CcdChain& c) {
  if (c.joints.empty()) throw ParameterError("chain", "has no joints");
  if (!c.base_position.allFinite() || !c.base_rotation.allFinite() || !c.end_offset.allFinite())
    throw ParameterError("chain", "base or end offset is not finite");
  for (std::size_t i = 0; i < c.joints.size(); ++i) {
    const auto& j = c.joints[i];
    const std::string name = "chain.joints[" + std::to_string(i) + "]";
    if (!j.offset.allFinite() || !j.axis.allFinite()) throw ParameterError(name, "is not finite");
    if (std::abs(j.axis.norm() - 1.0) > 1e-6) throw ParameterError(name, "axis must be a unit vector");
    if (!(j.min_angle <= j.max_angle) || !std::isfinite(j.min_angle) || !std::isfinite(j.max_angle))
      throw ParameterError(name, "ROM minimum must be finite and not exceed its maximum");
  }
}

// World rotation R[i] and position P[i] of every joint frame (after its rotation).
void forward(const CcdChain& c, const double* q, std::vector<Eigen::Matrix3d>& R,
             std::vector<Eigen::Vector3d>& P) {
  Eigen::Matrix3d r = c.base_rotation;
  Eigen::Vector3d p = c.base_position;
  for (std::size_t i = 0; i < c.joints.size(); ++i) {
    p += r * c.joints[i].offset;
    r = r * Eigen::AngleAxisd(q[i], c.joints[i].axis).toRotationMatrix();
    R[i] = r;
    P[i] = p;
  }
}

}  // namespace

Eigen::Vector3d ccd_forward_kinematics(const CcdChain& c, ConstDoubles q,
                                       std::vector<Eigen::Vector3d>* joint_positions) {
  check_chain(c);
  if (q.size != c.joints.size()) throw ParameterError("angles", "needs one angle per joint");
  require_finite(q, "angles");
  std::vector<Eigen::Matrix3d> R(c.joints.size());
  std::vector<Eigen::Vector3d> P(c.joints.size());
  forward(c, q.data, R, P);
  if (joint_positions) *joint_positions = P;
  return P.back() + R.back() * c.end_offset;
}

CcdIkResult solve_ccd_ik(const CcdChain& c, ConstDoubles initial, const Eigen::Vector3d& target,
                         const CcdIkOptions& o) {
  check_chain(c);
  const std::size_t n = c.joints.size();
  if (initial.size != n) throw ParameterError("initial_angles", "needs one angle per joint");
  require_finite(initial, "initial_angles");
  if (!target.allFinite()) throw ParameterError("target", "is not finite");
  if (o.max_iterations < 1) throw ParameterError("max_iterations", "must be >= 1");
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance))
    throw ParameterError("tolerance", "must be a finite distance > 0");
  if (!(o.max_step_deg > 0.0) || !std::isfinite(o.max_step_deg))
    throw ParameterError("max_step_deg", "must be > 0");
  const double max_step = deg_to_rad(o.max_step_deg);

  CcdIkResult r;
  r.angles.assign(initial.data, initial.data + n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = std::clamp(r.angles[i], c.joints[i].min_angle, c.joints[i].max_angle);
    r.initial_clamped |= v != r.angles[i];
    r.angles[i] = v;
  }
  std::vector<Eigen::Matrix3d> R(n);  // workspace: no allocation inside the loop
  std::vector<Eigen::Vector3d> P(n);
  forward(c, r.angles.data(), R, P);
  Eigen::Vector3d end = P.back() + R.back() * c.end_offset;
  double err = (end - target).norm();
  while (err > o.tolerance && r.iterations < o.max_iterations) {
    ++r.iterations;
    const double before = err;
    for (std::size_t i = n; i-- > 0;) {
      const Eigen::Vector3d a = R[i] * c.joints[i].axis;  // axis is fixed by its own rotation
      Eigen::Vector3d u = end - P[i], v = target - P[i];
      u -= u.dot(a) * a;
      v -= v.dot(a) * a;
      if (u.squaredNorm() < 1e-24 || v.squaredNorm() < 1e-24) continue;
      double delta = std::atan2(a.dot(u.cross(v)), u.dot(v));
      delta = std::clamp(delta, -max_step, max_step);
      const double next = std::clamp(r.angles[i] + delta, c.joints[i].min_angle, c.joints[i].max_angle);
      delta = next - r.angles[i];
      if (delta == 0.0) continue;
      r.angles[i] = next;
      // frames of joints < i are unchanged; the end turns about (P[i], a)
      end = P[i] + Eigen::AngleAxisd(delta, a) * (end - P[i]);
    }
    forward(c, r.angles.data(), R, P);  // refresh frames (and round-off) for the next sweep
    end = P.back() + R.back() * c.end_offset;
    err = (end - target).norm();
    if (before - err < o.stall_improvement) break;
  }
  r.end_position = end;
  r.error = err;
  r.converged = err <= o.tolerance;
  return r;
}

}  // namespace asiswalk::gait
