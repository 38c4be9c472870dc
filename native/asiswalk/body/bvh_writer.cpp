#include "asiswalk/body/bvh_writer.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <algorithm>

#include "asiswalk/error.hpp"

namespace asiswalk::body {

namespace {

int axis_index(char c) {
  if (c == 'X' || c == 'x') return 0;
  if (c == 'Y' || c == 'y') return 1;
  if (c == 'Z' || c == 'z') return 2;
  return -1;
}

double nearest_turn(double a, double ref) {
  return a + 2 * M_PI * std::round((ref - a) / (2 * M_PI));
}

void append(std::string& s, double v, int precision) {
  char buf[64];
  if (std::abs(v) < 0.5 * std::pow(10.0, -precision)) v = 0.0;  // no "-0.000000"
  int n = std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  if (n < 0) return;
  if (static_cast<std::size_t>(n) < sizeof buf) {
    s.append(buf, static_cast<std::size_t>(n));
  } else {  // a huge value: %f needs more room
    std::string big(static_cast<std::size_t>(n) + 1, '\0');
    std::snprintf(big.data(), big.size(), "%.*f", precision, v);
    s.append(big.data(), static_cast<std::size_t>(n));
  }
}

}  // namespace

void euler_from_quaternion(const double qv[4], const char order[3], const double* previous, double out[3]) {
  int i = axis_index(order[0]), j = axis_index(order[1]), k = axis_index(order[2]);
  Eigen::Matrix3d R = Eigen::Quaterniond(qv[0], qv[1], qv[2], qv[3]).normalized().toRotationMatrix();
  // R = R_i(a) R_j(b) R_k(c); eps = +1 for cyclic (i, j, k).
  double eps = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  double sb = std::clamp(eps * R(i, k), -1.0, 1.0);
  double b = std::asin(sb);
  double a, c;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-eps * R(j, k), R(k, k));
    c = std::atan2(-eps * R(i, j), R(i, i));
  } else {  // gimbal lock: put everything in a
    c = previous ? previous[2] : 0.0;
    Eigen::Matrix3d Rc = Eigen::AngleAxisd(c, Eigen::Vector3d::Unit(k)).toRotationMatrix();
    Eigen::Matrix3d Rb = Eigen::AngleAxisd(b, Eigen::Vector3d::Unit(j)).toRotationMatrix();
    Eigen::Matrix3d Ra = R * (Rb * Rc).transpose();
    a = Eigen::AngleAxisd(Ra).angle() * (Eigen::AngleAxisd(Ra).axis()[i] >= 0 ? 1 : -1);
  }
  double s1[3] = {a, b, c};
  double s2[3] = {a + M_PI, M_PI - b, c + M_PI};
  if (!previous) {
    for (int n = 0; n < 3; ++n) out[n] = s1[n];
    return;
  }
  double d1 = 0, d2 = 0;
  for (int n = 0; n < 3; ++n) {
    s1[n] = nearest_turn(s1[n], previous[n]);
    s2[n] = nearest_turn(s2[n], previous[n]);
    d1 += std::abs(s1[n] - previous[n]);
    d2 += std::abs(s2[n] - previous[n]);
  }
  const double* s = d2 < d1 ? s2 : s1;
  for (int n = 0; n < 3; ++n) out[n] = s[n];
}

std::string format_bvh(const Motion& m, const BvhWriteOptions& o) {
  validate_motion(m);
  if (o.up_axis != 'y' && o.up_axis != 'z' && o.up_axis != 'Y' && o.up_axis != 'Z')
    throw ParameterError("up_axis", "must be 'y' or 'z'");
  if (!(o.metres_per_unit > 0 && o.metres_per_unit <= 1e3))
    throw ParameterError("metres_per_unit", "must be in (0, 1000]");
  if (o.rotation_order.size() != 3) throw ParameterError("rotation_order", "must be a permutation of XYZ");
  {
    int seen = 0;
    for (char c : o.rotation_order) {
      int a = axis_index(c);
      if (a < 0 || (seen & (1 << a))) throw ParameterError("rotation_order", "must be a permutation of XYZ");
      seen |= 1 << a;
    }
  }
  if (o.precision < 1 || o.precision > 12) throw ParameterError("precision", "must be in [1, 12]");
  const bool yup = o.up_axis == 'y' || o.up_axis == 'Y';
  // Z-up -> file: inverse of the reader's (x, y, z) -> (x, -z, y).
  Eigen::Quaterniond conv = yup ? Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()))
                                : Eigen::Quaterniond::Identity();
  Eigen::Matrix3d R = conv.toRotationMatrix();
  const double inv = 1.0 / o.metres_per_unit;
  const std::size_t J = m.names.size();
  std::vector<char> pos_channels(J, 0);
  for (std::size_t j = 0; j < J; ++j)
    pos_channels[j] = !m.is_end_site[j] && (m.parents[j] < 0 || m.channels[j].find('p') != std::string::npos);
  std::vector<std::vector<int>> children(J);
  for (std::size_t j = 0; j < J; ++j)
    if (m.parents[j] >= 0) children[static_cast<std::size_t>(m.parents[j])].push_back(static_cast<int>(j));

  std::string s = "HIERARCHY\n";
  std::string rot_names;
  for (char c : o.rotation_order) rot_names += std::string(" ") + char(std::toupper(c)) + "rotation";
  std::vector<int> order;  // joints with channels, in file order
  std::function<void(int, int)> emit = [&](int j, int depth) {
    std::string ind(static_cast<std::size_t>(depth), '\t');
    Eigen::Vector3d off = inv * (R * Eigen::Vector3d(&m.offsets[static_cast<std::size_t>(j) * 3]));
    if (m.is_end_site[j]) {
      s += ind + "End Site\n" + ind + "{\n" + ind + "\tOFFSET";
    } else {
      s += ind + (m.parents[j] < 0 ? "ROOT " : "JOINT ") + m.names[j] + "\n" + ind + "{\n" + ind + "\tOFFSET";
    }
    for (int k = 0; k < 3; ++k) {
      s += ' ';
      append(s, off[k], o.precision);
    }
    s += '\n';
    if (!m.is_end_site[j]) {
      s += ind + "\tCHANNELS " + (pos_channels[j] ? "6 Xposition Yposition Zposition" : "3") + rot_names + "\n";
      order.push_back(j);
    }
    for (int c : children[static_cast<std::size_t>(j)]) emit(c, depth + 1);
    s += ind + "}\n";
  };
  for (std::size_t j = 0; j < J; ++j)
    if (m.parents[j] < 0) emit(static_cast<int>(j), 0);
  s += "MOTION\nFrames: " + std::to_string(m.frames) + "\nFrame Time: ";
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.8g", m.frame_time);
    s += buf;
  }
  s += '\n';
  const char ord[3] = {static_cast<char>(std::toupper(o.rotation_order[0])),
                       static_cast<char>(std::toupper(o.rotation_order[1])),
                       static_cast<char>(std::toupper(o.rotation_order[2]))};
  std::vector<double> prev(J * 3, 0.0);
  Eigen::Quaterniond ci = conv.conjugate();
  for (std::int64_t f = 0; f < m.frames; ++f) {
    bool first = true;
    for (int j : order) {
      std::size_t idx = static_cast<std::size_t>(f) * J + static_cast<std::size_t>(j);
      if (pos_channels[static_cast<std::size_t>(j)]) {
        Eigen::Vector3d t = inv * (R * Eigen::Vector3d(&m.translations[idx * 3]));
        for (int k = 0; k < 3; ++k) {
          if (!first) s += ' ';
          first = false;
          append(s, t[k], o.precision);
        }
      }
      const double* qv = &m.rotations[idx * 4];
      Eigen::Quaterniond q = conv * Eigen::Quaterniond(qv[0], qv[1], qv[2], qv[3]) * ci;
      double qa[4] = {q.w(), q.x(), q.y(), q.z()};
      double e[3];
      euler_from_quaternion(qa, ord, f == 0 ? nullptr : &prev[static_cast<std::size_t>(j) * 3], e);
      for (int k = 0; k < 3; ++k) {
        prev[static_cast<std::size_t>(j) * 3 + k] = e[k];
        if (!first) s += ' ';
        first = false;
        append(s, e[k] * (180.0 / M_PI), o.precision);
      }
    }
    s += '\n';
  }
  return s;
}

void write_bvh(const Motion& m, const std::string& path, const BvhWriteOptions& o) {
  std::string text = format_bvh(m, o);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FileError(path, "cannot open the file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw FileError(path, "cannot write the file");
}

}  // namespace asiswalk::body
