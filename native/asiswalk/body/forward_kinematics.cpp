#include "asiswalk/body/forward_kinematics.hpp"

#include <Eigen/Geometry>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk::body {

void forward_kinematics_frame(const Motion& m, std::int64_t frame, double* pos, double* rot) {
  const std::size_t J = m.names.size();
  const double* q = m.rotations.data() + static_cast<std::size_t>(frame) * J * 4;
  const double* t = m.translations.data() + static_cast<std::size_t>(frame) * J * 3;
  // World rotations are kept in `rot` when given, else on a small stack/heap buffer.
  thread_local std::vector<double> scratch;
  double* wr = rot;
  if (!wr) {
    scratch.resize(J * 4);
    wr = scratch.data();
  }
  for (std::size_t j = 0; j < J; ++j) {
    Eigen::Quaterniond lq(q[j * 4], q[j * 4 + 1], q[j * 4 + 2], q[j * 4 + 3]);
    Eigen::Map<const Eigen::Vector3d> lt(t + j * 3);
    Eigen::Map<Eigen::Vector3d> wp(pos + j * 3);
    int p = m.parents[j];
    Eigen::Quaterniond wq;
    if (p < 0) {
      wq = lq;
      wp = lt;
    } else {
      Eigen::Quaterniond pq(wr[p * 4], wr[p * 4 + 1], wr[p * 4 + 2], wr[p * 4 + 3]);
      wq = pq * lq;
      wp = Eigen::Map<const Eigen::Vector3d>(pos + p * 3) + pq * lt;
    }
    wr[j * 4] = wq.w(); wr[j * 4 + 1] = wq.x(); wr[j * 4 + 2] = wq.y(); wr[j * 4 + 3] = wq.z();
  }
}

FkResult forward_kinematics(const Motion& m, const FkOptions& o) {
  validate_motion(m);
  if (o.first_frame < 0 || o.first_frame >= m.frames)
    throw ParameterError("first_frame", "must be in [0, " + std::to_string(m.frames) + ")");
  std::int64_t n = o.frame_count < 0 ? m.frames - o.first_frame : o.frame_count;
  if (o.first_frame + n > m.frames)
    throw ParameterError("frame_count", "runs past the last frame");
  const std::size_t J = m.names.size();
  FkResult r;
  r.frames = n;
  r.joints = static_cast<std::int64_t>(J);
  r.positions.resize(static_cast<std::size_t>(n) * J * 3);
  if (o.rotations) r.rotations.resize(static_cast<std::size_t>(n) * J * 4);
  std::vector<double> pos(J * 3), rot(J * 4);
  for (std::int64_t f = 0; f < n; ++f) {
    forward_kinematics_frame(m, o.first_frame + f, pos.data(), rot.data());
    float* po = r.positions.data() + static_cast<std::size_t>(f) * J * 3;
    for (std::size_t i = 0; i < J * 3; ++i) po[i] = static_cast<float>(pos[i]);
    if (o.rotations) {
      float* ro = r.rotations.data() + static_cast<std::size_t>(f) * J * 4;
      for (std::size_t i = 0; i < J * 4; ++i) ro[i] = static_cast<float>(rot[i]);
    }
  }
  return r;
}

}  // namespace asiswalk::body
