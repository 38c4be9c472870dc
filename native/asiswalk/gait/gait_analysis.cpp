#include "asiswalk/gait/gait_analysis.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

namespace {

using body::kDhmDofCount;
using body::kDhmJointCount;
using Eigen::Vector3d;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::size_t n = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), v.end());
  return v[n];
}

// Runs of true in c, after filling gaps <= max_gap and dropping runs < min_len.
std::vector<std::pair<std::int64_t, std::int64_t>> runs(std::vector<std::uint8_t> c, std::int64_t min_len,
                                                        std::int64_t max_gap) {
  const std::int64_t n = static_cast<std::int64_t>(c.size());
  // Fill short gaps between contacts.
  for (std::int64_t i = 0; i < n;) {
    if (c[static_cast<std::size_t>(i)]) {
      ++i;
      continue;
    }
    std::int64_t j = i;
    while (j < n && !c[static_cast<std::size_t>(j)]) ++j;
    if (i > 0 && j < n && j - i <= max_gap)
      for (std::int64_t k = i; k < j; ++k) c[static_cast<std::size_t>(k)] = 1;
    i = j;
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::int64_t i = 0; i < n;) {
    if (!c[static_cast<std::size_t>(i)]) {
      ++i;
      continue;
    }
    std::int64_t j = i;
    while (j < n && c[static_cast<std::size_t>(j)]) ++j;
    if (j - i >= min_len) out.emplace_back(i, j);  // [i, j)
    i = j;
  }
  return out;
}

// Linear interpolation of row data (rows x cols) at fractional row t.
void lerp_row(const std::vector<double>& data, std::size_t cols, double t, double* out) {
  std::size_t rows = data.size() / cols;
  double tc = std::clamp(t, 0.0, static_cast<double>(rows - 1));
  std::size_t i = static_cast<std::size_t>(std::floor(tc));
  if (i >= rows - 1) i = rows - 2;
  double a = tc - static_cast<double>(i);
  for (std::size_t k = 0; k < cols; ++k) out[k] = (1 - a) * data[i * cols + k] + a * data[(i + 1) * cols + k];
}

constexpr int kLegDof[2][7] = {{6, 7, 8, 9, 10, 11, 12}, {13, 14, 15, 16, 17, 18, 19}};

}  // namespace

GaitAnalysisResult analyse_gait(const body::Dhm& dhm, const double* dofs, std::int64_t frames,
                                double frame_time, const std::string& source,
                                const GaitAnalysisOptions& o) {
  if (frames < 3) throw FormatError(FileKind::Motion, source, -1, -1, "no detectable gait cycle: fewer than 3 frames");
  if (!(frame_time > 0 && std::isfinite(frame_time))) throw ParameterError("frame_time", "must be > 0");
  if (!(o.contact_height > 0 && o.contact_height <= 0.2)) throw ParameterError("contact_height", "must be in (0, 0.2] m");
  if (!(o.contact_speed > 0 && o.contact_speed <= 5)) throw ParameterError("contact_speed", "must be in (0, 5] m/s");
  if (!(o.min_contact_time >= 0 && o.min_contact_time <= 1)) throw ParameterError("min_contact_time", "must be in [0, 1] s");
  if (!(o.min_gap_time >= 0 && o.min_gap_time <= 1)) throw ParameterError("min_gap_time", "must be in [0, 1] s");
  if (!(o.min_step_time > 0 && o.max_step_time > o.min_step_time)) throw ParameterError("min_step_time", "need 0 < min < max");
  if (o.phase_samples < 3 || o.phase_samples > 10000) throw ParameterError("phase_samples", "must be in [3, 10000]");
  if (dhm.foot_points.size() != 12) throw ParameterError("body", "expected 6 foot points per foot");
  for (std::int64_t i = 0; i < frames * kDhmDofCount; ++i)
    if (!std::isfinite(dofs[i])) throw ParameterError("dofs", "non-finite value at frame " + std::to_string(i / kDhmDofCount));

  const std::size_t F = static_cast<std::size_t>(frames);
  GaitAnalysisResult r;
  r.frames = frames;
  r.frame_time = frame_time;
  // FK: joints and foot points per frame.
  std::vector<double> joints(F * kDhmJointCount * 3), feet(F * 12 * 3);
  for (std::size_t f = 0; f < F; ++f)
    body::dhm_pose(dhm, dofs + f * kDhmDofCount, &joints[f * kDhmJointCount * 3], nullptr, &feet[f * 36]);
  auto foot_pt = [&](std::size_t f, int side, int k) { return Vector3d(&feet[(f * 12 + static_cast<std::size_t>(side * 6 + k)) * 3]); };
  auto joint = [&](std::size_t f, int j) { return Vector3d(&joints[(f * kDhmJointCount + static_cast<std::size_t>(j)) * 3]); };
  r.heel.resize(F * 6);
  r.toe.resize(F * 6);
  for (std::size_t f = 0; f < F; ++f)
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 3; ++k) {
        r.heel[(f * 2 + static_cast<std::size_t>(s)) * 3 + static_cast<std::size_t>(k)] = foot_pt(f, s, 0)[k];
        r.toe[(f * 2 + static_cast<std::size_t>(s)) * 3 + static_cast<std::size_t>(k)] = foot_pt(f, s, 5)[k];
      }

  // Contact: a heel, ball or toe point low (relative to its own lowest level) and slow.
  r.contact.assign(F * 2, 0);
  const std::int64_t min_len = std::max<std::int64_t>(2, static_cast<std::int64_t>(std::lround(o.min_contact_time / frame_time)));
  const std::int64_t max_gap = static_cast<std::int64_t>(std::lround(o.min_gap_time / frame_time));
  std::vector<std::pair<std::int64_t, std::int64_t>> stance[2];
  for (int s = 0; s < 2; ++s) {
    std::vector<std::uint8_t> c(F, 0);
    for (int k : {0, 3, 4, 5}) {
      std::vector<double> z(F);
      for (std::size_t f = 0; f < F; ++f) z[f] = foot_pt(f, s, k).z();
      double floor_z = percentile(z, 0.02);
      for (std::size_t f = 0; f < F; ++f) {
        std::size_t a = f == 0 ? 0 : f - 1, b = f + 1 < F ? f + 1 : F - 1;
        Vector3d v = (foot_pt(b, s, k) - foot_pt(a, s, k)) / (static_cast<double>(b - a) * frame_time);
        double hs = std::hypot(v.x(), v.y());
        if (z[f] < floor_z + o.contact_height && hs < o.contact_speed) c[f] = 1;
      }
    }
    stance[s] = runs(c, min_len, max_gap);
    for (auto [a, b] : stance[s])
      for (std::int64_t f = a; f < b; ++f) r.contact[static_cast<std::size_t>(f) * 2 + static_cast<std::size_t>(s)] = 1;
    for (auto [a, b] : stance[s]) {
      if (a > 0) r.heel_strikes[s].push_back(a);
      if (b < frames) r.toe_offs[s].push_back(b);
    }
  }

  auto horiz = [](const Vector3d& v) { return std::hypot(v.x(), v.y()); };
  // Strides: consecutive heel strikes of one foot with one of the other foot between.
  for (int s = 0; s < 2; ++s) {
    const auto& hs = r.heel_strikes[s];
    for (std::size_t i = 0; i + 1 < hs.size(); ++i) {
      std::int64_t a = hs[i], b = hs[i + 1];
      int between = 0;
      for (std::int64_t h : r.heel_strikes[1 - s]) between += (h > a && h < b);
      double dur = static_cast<double>(b - a) * frame_time;
      if (between != 1 || dur < 2 * o.min_step_time || dur > 2 * o.max_step_time) continue;
      GaitStride st;
      st.foot = s;
      st.start_frame = a;
      st.end_frame = b;
      st.duration = dur;
      st.length = horiz(foot_pt(static_cast<std::size_t>(b), s, 0) - foot_pt(static_cast<std::size_t>(a), s, 0));
      std::int64_t both = 0;
      for (std::int64_t f = a; f < b; ++f)
        both += r.contact[static_cast<std::size_t>(f) * 2] && r.contact[static_cast<std::size_t>(f) * 2 + 1];
      st.double_support = static_cast<double>(both) / static_cast<double>(b - a);
      r.strides.push_back(st);
    }
  }
  std::sort(r.strides.begin(), r.strides.end(),
            [](const GaitStride& x, const GaitStride& y) { return x.start_frame < y.start_frame; });

  // Steps: heel strike of A, then the next heel strike of B before A strikes again.
  const int N = o.phase_samples;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) r.phases.push_back(static_cast<double>(i) / (N - 1));
  std::vector<double> dof_rows(dofs, dofs + F * kDhmDofCount);
  // Unwrap the heading so interpolation never crosses +-180.
  for (std::size_t f = 1; f < F; ++f) {
    double& h = dof_rows[f * kDhmDofCount + 3];
    double p = dof_rows[(f - 1) * kDhmDofCount + 3];
    h += 360.0 * std::round((p - h) / 360.0);
  }
  for (int a = 0; a < 2; ++a) {
    int b = 1 - a;
    for (std::int64_t h0 : r.heel_strikes[a]) {
      std::int64_t h1 = -1, next_a = std::numeric_limits<std::int64_t>::max();
      for (std::int64_t h : r.heel_strikes[a])
        if (h > h0) next_a = std::min(next_a, h);
      for (std::int64_t h : r.heel_strikes[b])
        if (h > h0 && h < next_a && (h1 < 0 || h < h1)) h1 = h;
      if (h1 < 0) continue;
      double dur = static_cast<double>(h1 - h0) * frame_time;
      if (dur < o.min_step_time || dur > o.max_step_time) continue;
      std::int64_t to = -1;
      for (std::int64_t t : r.toe_offs[b])
        if (t > h0 && t < h1) to = t;
      if (to < 0) continue;  // the swing foot never left the floor
      GaitStep st;
      st.stance_foot = a;
      st.start_frame = static_cast<double>(h0);
      st.end_frame = static_cast<double>(h1);
      st.duration = dur;
      st.swing_toe_off_phase = static_cast<double>(to - h0) / static_cast<double>(h1 - h0);
      Vector3d o0 = foot_pt(static_cast<std::size_t>(h0), a, 0);
      o0.z() = 0.0;
      Vector3d pdir = joint(static_cast<std::size_t>(h1), body::kPelvis) - joint(static_cast<std::size_t>(h0), body::kPelvis);
      pdir.z() = 0;
      if (pdir.norm() < 1e-3) {
        double yaw = dof_rows[static_cast<std::size_t>(h0) * kDhmDofCount + 3] * M_PI / 180.0;
        pdir = Vector3d(-std::sin(yaw), std::cos(yaw), 0);
      }
      Vector3d Y = pdir.normalized(), Z = Vector3d::UnitZ(), X = Y.cross(Z);
      for (int k = 0; k < 3; ++k) st.origin[k] = o0[k];
      st.heading = std::atan2(-Y.x(), Y.y()) * 180.0 / M_PI;
      auto local = [&](const Vector3d& p) {
        Vector3d d = p - o0;
        return Vector3d(d.dot(X), d.dot(Y), d.dot(Z));
      };
      std::vector<double> row(kDhmDofCount), jp(kDhmJointCount * 3), fp(36);
      for (int i = 0; i < N; ++i) {
        double phi = r.phases[static_cast<std::size_t>(i)];
        double t = static_cast<double>(h0) + phi * static_cast<double>(h1 - h0);
        lerp_row(dof_rows, kDhmDofCount, t, row.data());
        st.dofs.insert(st.dofs.end(), row.begin(), row.end());
        for (int k = 0; k < 7; ++k) {
          st.stance_angles.push_back(row[static_cast<std::size_t>(kLegDof[a][k])]);
          st.swing_angles.push_back(row[static_cast<std::size_t>(kLegDof[b][k])]);
        }
        body::dhm_pose(dhm, row.data(), jp.data(), nullptr, fp.data());
        auto J = [&](int j) { return Vector3d(&jp[static_cast<std::size_t>(j) * 3]); };
        auto P = [&](int side, int k) { return Vector3d(&fp[static_cast<std::size_t>(side * 6 + k) * 3]); };
        auto push = [](std::vector<double>& v, const Vector3d& p) { v.insert(v.end(), {p.x(), p.y(), p.z()}); };
        push(st.pelvis, local(J(body::kPelvis)));
        push(st.swing_ankle, local(J(b == 0 ? body::kAnkleL : body::kAnkleR)));
        push(st.stance_ankle, local(J(a == 0 ? body::kAnkleL : body::kAnkleR)));
        push(st.stance_heel, local(P(a, 0)));
        push(st.swing_heel, local(P(b, 0)));
        push(st.swing_toe, local(P(b, 5)));
        // Elevation angle: between the sole (toe -> heel) and the vertical, in the sagittal sense.
        for (int side : {a, b}) {
          Vector3d sole = P(side, 0) - P(side, 5);
          double e = std::acos(std::clamp(sole.normalized().z(), -1.0, 1.0)) * 180.0 / M_PI;
          (side == a ? st.elevation_stance : st.elevation_swing).push_back(e);
        }
      }
      st.initial_posture.assign(st.dofs.end() - kDhmDofCount, st.dofs.end());
      st.length = st.swing_heel[static_cast<std::size_t>(N - 1) * 3 + 1] - st.stance_heel[1];
      r.steps.push_back(std::move(st));
    }
  }
  std::sort(r.steps.begin(), r.steps.end(), [](const GaitStep& x, const GaitStep& y) { return x.start_frame < y.start_frame; });
  if (r.steps.empty()) {
    std::string why = "no detectable gait cycle: heel strikes left " + std::to_string(r.heel_strikes[0].size()) +
                      ", right " + std::to_string(r.heel_strikes[1].size()) +
                      ", and no heel strike followed by the other foot's within " + std::to_string(o.max_step_time) + " s";
    throw FormatError(FileKind::Motion, source, -1, -1, why);
  }
  // Reference step: the most typical one, nearest the median duration and length.
  {
    std::vector<double> dur, len;
    for (const GaitStep& st : r.steps) dur.push_back(st.duration), len.push_back(st.length);
    double md = percentile(dur, 0.5), ml = std::max(percentile(len, 0.5), 0.05);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < r.steps.size(); ++i) {
      double score = std::abs(r.steps[i].duration - md) / md + std::abs(r.steps[i].length - ml) / ml;
      if (score < best) best = score, r.reference_step = static_cast<int>(i);
    }
  }
  // Medians: robust to the start and stop strides of clips such as "start, walk, stop".
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    std::vector<double> st;
    for (const GaitStep& x : r.steps) st.push_back(x.duration);
    r.cadence = 60.0 / percentile(st, 0.5);
  }
  if (!r.strides.empty()) {
    std::vector<double> len, dur, ds;
    for (const GaitStride& x : r.strides) len.push_back(x.length), dur.push_back(x.duration), ds.push_back(x.double_support);
    r.stride_length = percentile(len, 0.5);
    r.stride_time = percentile(dur, 0.5);
    r.speed = r.stride_length / r.stride_time;
    r.double_support = percentile(ds, 0.5);
  } else {
    r.stride_length = r.stride_time = r.speed = r.double_support = nan;
  }
  return r;
}

}  // namespace asiswalk::gait
