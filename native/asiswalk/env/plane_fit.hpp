#pragma once
// Least-squares plane through a set of points (PCA of their covariance, in double),
// shared by the graph, stair and ramp stages.
#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <vector>

namespace asiswalk::env {

struct PlaneFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, n.z >= 0
  std::size_t count = 0;
  double slope_deg() const {
    return std::acos(std::min(1.0, std::abs(normal.z()))) * 180.0 / 3.14159265358979323846;
  }
  // Height of the plane at (x, y); the centroid's z for a vertical plane.
  double z_at(double x, double y) const {
    if (std::abs(normal.z()) < 1e-9) return centroid.z();
    return centroid.z() - (normal.x() * (x - centroid.x()) + normal.y() * (y - centroid.y())) /
                              normal.z();
  }
};

// Plane through rows `idx` of the (N,3) float array `xyz`.
template <class Index>
PlaneFit fit_plane(const float* xyz, const std::vector<Index>& idx) {
  PlaneFit fit;
  fit.count = idx.size();
  if (idx.empty()) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (Index i : idx) mean += Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  mean /= double(idx.size());
  fit.centroid = mean;
  if (idx.size() < 3) return fit;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (Index i : idx) {
    Eigen::Vector3d d = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  // A collinear set has no plane: keep the horizontal default.
  if (eig.eigenvalues()(1) <= 1e-12 * std::max(1.0, eig.eigenvalues()(2))) return fit;
  fit.normal = n.normalized();
  return fit;
}

}  // namespace asiswalk::env
