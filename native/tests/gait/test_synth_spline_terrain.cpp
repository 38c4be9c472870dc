// Cubic spline (A8/A10/A11 interpolant) and A9 terrain adaptation, Eqs. 2-5.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "asiswalk/error.hpp"
#include "asiswalk/gait/cubic_spline.hpp"
#include "asiswalk/gait/terrain_adaptation.hpp"

using namespace asiswalk;
using namespace asiswalk::gait;

TEST_CASE("clamped cubic spline interpolates its knots and end slopes") {
  std::vector<double> x{0.0, 0.2, 0.5, 0.6, 1.0}, y{1.0, -0.5, 0.25, 2.0, 0.0};
  CubicSplineOptions o;
  o.start = SplineEnd::clamped(0.7);
  o.end = SplineEnd::clamped(-3.0);
  auto s = fit_cubic_spline(x, y, o);
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(s(x[i]) == doctest::Approx(y[i]).epsilon(1e-14));
  CHECK(s.derivative(0.0) == doctest::Approx(0.7).epsilon(1e-12));
  CHECK(s.derivative(1.0) == doctest::Approx(-3.0).epsilon(1e-12));
  // C1 and C2 at interior knots
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    const double e = 1e-9;
    CHECK(s.derivative(x[i] - e) == doctest::Approx(s.derivative(x[i] + e)).epsilon(1e-6));
    CHECK(s.second_derivative(x[i] - e) ==
          doctest::Approx(s.second_derivative(x[i] + e)).epsilon(1e-6));
  }
}

TEST_CASE("natural spline has zero end curvature and reproduces a line exactly") {
  std::vector<double> x{0.0, 0.3, 0.4, 1.0}, y{2.0, 2.9, 3.2, 5.0};  // y = 2 + 3x
  auto s = fit_cubic_spline(x, y);
  CHECK(s.second_derivative(0.0) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(s.second_derivative(1.0) == doctest::Approx(0.0).epsilon(1e-12));
  std::vector<double> q{0.05, 0.33, 0.77}, out(3);
  evaluate_cubic_spline(s, q, out.data());
  for (int i = 0; i < 3; ++i) CHECK(out[i] == doctest::Approx(2.0 + 3.0 * q[i]).epsilon(1e-13));
}

TEST_CASE("two-knot clamped spline is the Hermite cubic (reproduces any cubic)") {
  auto f = [](double t) { return 1.0 - 2.0 * t + 0.5 * t * t + 4.0 * t * t * t; };
  auto df = [](double t) { return -2.0 + t + 12.0 * t * t; };
  std::vector<double> x{0.0, 1.0}, y{f(0.0), f(1.0)};
  CubicSplineOptions o{SplineEnd::clamped(df(0.0)), SplineEnd::clamped(df(1.0))};
  auto s = fit_cubic_spline(x, y, o);
  for (double t : {0.1, 0.45, 0.9}) CHECK(s(t) == doctest::Approx(f(t)).epsilon(1e-13));
}

TEST_CASE("vectorised evaluation matches pointwise evaluation, sorted or not") {
  std::vector<double> x{0.0, 0.25, 0.5, 0.75, 1.0}, y{0.0, 1.0, 0.0, -1.0, 0.0};
  auto s = fit_cubic_spline(x, y, {SplineEnd::clamped(6.0), SplineEnd::clamped(6.0)});
  std::vector<double> q{0.9, 0.1, 0.5, 0.51, 0.0, 1.0, 0.3}, v(q.size()), d(q.size());
  evaluate_cubic_spline(s, q, v.data(), 0);
  evaluate_cubic_spline(s, q, d.data(), 1);
  for (std::size_t i = 0; i < q.size(); ++i) {
    CHECK(v[i] == s(q[i]));
    CHECK(d[i] == s.derivative(q[i]));
  }
}

TEST_CASE("spline rejects bad knots and values") {
  std::vector<double> x{0.0, 0.5, 0.5}, y{1, 2, 3};
  CHECK_THROWS_AS(fit_cubic_spline(x, y), ParameterError);
  std::vector<double> x1{0.0}, y1{1.0};
  CHECK_THROWS_AS(fit_cubic_spline(x1, y1), ParameterError);
  std::vector<double> x2{0.0, 1.0}, y2{1.0, NAN};
  CHECK_THROWS_AS(fit_cubic_spline(x2, y2), ParameterError);
  std::vector<double> y3{1.0};
  CHECK_THROWS_AS(fit_cubic_spline(x2, y3), ParameterError);
  std::vector<double> ok{1.0, 2.0}, q{NAN}, out(1);
  auto s = fit_cubic_spline(x2, ok);
  CHECK_THROWS_AS(evaluate_cubic_spline(s, q, out.data()), ParameterError);
  CHECK_THROWS_AS(fit_cubic_spline(x2, ok, {SplineEnd::clamped(INFINITY), {}}), ParameterError);
}

TEST_CASE("Eq. 5: g_A boundary conditions") {
  const double h = 0.18;
  for (double v1 : {0.0, 0.05}) {
    for (double v2 : {h, -0.1}) {
      CHECK(ankle_height_offset(0.0, h, v1, v2) == 0.0);
      CHECK(ankle_height_offset(1.0, h, v1, v2) == doctest::Approx(h).epsilon(1e-15));
      const double e = 1e-6;
      const double d0 = (ankle_height_offset(e, h, v1, v2) - ankle_height_offset(-e, h, v1, v2)) / (2 * e);
      const double d1 = (ankle_height_offset(1 + e, h, v1, v2) - ankle_height_offset(1 - e, h, v1, v2)) / (2 * e);
      CHECK(d0 == doctest::Approx(v1).epsilon(1e-8));
      CHECK(d1 == doctest::Approx(v2).epsilon(1e-8));
    }
  }
  // paper defaults v1 = 0, v2 = h_t: g_A(phi) = -h phi^3 + 2 h phi^2
  CHECK(ankle_height_offset(0.5, h, 0.0, h) == doctest::Approx(-h / 8 + h / 2).epsilon(1e-15));
}

namespace {
// A synthetic flat step in the paper's frame: pelvis advances 0.7 m, the swing ankle 1.4 m,
// both non-uniformly in phase so that phi' != phi.
struct FlatStep {
  std::vector<double> phases, pelvis, ankle;
  explicit FlatStep(std::size_t n = 101) {
    phases = uniform_phases(n);
    for (double p : phases) {
      const double s = p - 0.1 * std::sin(2 * kPi * p) / (2 * kPi);  // monotone warp
      pelvis.insert(pelvis.end(), {0.02 * std::sin(kPi * p), 0.7 * s, 0.9 + 0.02 * std::cos(2 * kPi * p)});
      const double sa = s * s * (3 - 2 * s);
      ankle.insert(ankle.end(), {0.1, -0.7 + 1.4 * sa, 0.08 + 0.1 * std::sin(kPi * p)});
    }
  }
};
}  // namespace

TEST_CASE("Eqs. 2-4: pelvis end height rises by (y_P(1)-y_P(0))/(y_A(1)-y_A(0)) h_t") {
  FlatStep st;
  const double h = 0.17;
  auto r = adapt_to_terrain(st.phases, st.pelvis, st.ankle, h);
  const std::size_t n = st.phases.size();
  const double ratio = 0.7 / 1.4;
  CHECK(r.pelvis_rise == doctest::Approx(ratio * h).epsilon(1e-12));
  CHECK(r.pelvis[3 * (n - 1) + 2] == doctest::Approx(st.pelvis[3 * (n - 1) + 2] + ratio * h).epsilon(1e-12));
  CHECK(r.pelvis[2] == doctest::Approx(st.pelvis[2]).epsilon(1e-15));
  CHECK(r.ankle[2] == doctest::Approx(st.ankle[2]).epsilon(1e-15));
  CHECK(r.ankle[3 * (n - 1) + 2] == doctest::Approx(st.ankle[3 * (n - 1) + 2] + h).epsilon(1e-12));
  CHECK(r.clamped_phases == 0);
  for (std::size_t i = 0; i < n; ++i) {  // x', y' unchanged
    CHECK(r.pelvis[3 * i] == st.pelvis[3 * i]);
    CHECK(r.ankle[3 * i + 1] == st.ankle[3 * i + 1]);
  }
  // an interior sample: z'_A = z_A(phi') + g_A(phi'), phi' = normalised y
  const std::size_t i = 37;
  const double pa = (st.ankle[3 * i + 1] - st.ankle[1]) / 1.4;
  CHECK(r.ankle_remapped_phase[i] == doctest::Approx(pa).epsilon(1e-12));
  // z_A at phi' by linear interpolation of the samples
  const double zf = pa * 100.0;
  const std::size_t k = static_cast<std::size_t>(zf);
  const double t = zf - k;
  const double z_at = st.ankle[3 * k + 2] * (1 - t) + st.ankle[3 * (k + 1) + 2] * t;
  CHECK(r.ankle[3 * i + 2] == doctest::Approx(z_at - h * pa * pa * pa + 2 * h * pa * pa).epsilon(1e-12));
}

TEST_CASE("h_t = 0 on a uniformly advancing step leaves the trajectories unchanged") {
  auto ph = uniform_phases(51);
  std::vector<double> p, a;
  for (double f : ph) {
    p.insert(p.end(), {0.0, 0.6 * f, 0.9 + 0.01 * f});
    a.insert(a.end(), {0.1, 1.2 * f, 0.1 + 0.05 * f});
  }
  auto r = adapt_to_terrain(ph, p, a, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(r.pelvis[i] == doctest::Approx(p[i]).epsilon(1e-14));
    CHECK(r.ankle[i] == doctest::Approx(a[i]).epsilon(1e-14));
  }
}

TEST_CASE("the locomotion direction may be any horizontal vector (world frame)") {
  FlatStep st;
  const double c = std::cos(0.6), s = std::sin(0.6);
  std::vector<double> pw(st.pelvis.size()), aw(st.ankle.size());
  for (std::size_t i = 0; i < st.phases.size(); ++i) {  // rotate about z so that +y -> (-s, c)
    for (auto [src, dst] : {std::pair{&st.pelvis, &pw}, std::pair{&st.ankle, &aw}}) {
      const double x = (*src)[3 * i], y = (*src)[3 * i + 1];
      (*dst)[3 * i] = c * x - s * y + 5.0;
      (*dst)[3 * i + 1] = s * x + c * y - 2.0;
      (*dst)[3 * i + 2] = (*src)[3 * i + 2];
    }
  }
  TerrainAdaptationOptions o;
  o.forward = {-s * 2.0, c * 2.0};  // not unit: normalised inside
  auto rl = adapt_to_terrain(st.phases, st.pelvis, st.ankle, -0.15);
  auto rw = adapt_to_terrain(st.phases, pw, aw, -0.15, o);
  for (std::size_t i = 0; i < st.phases.size(); ++i) {
    CHECK(rw.pelvis[3 * i + 2] == doctest::Approx(rl.pelvis[3 * i + 2]).epsilon(1e-12));
    CHECK(rw.ankle[3 * i + 2] == doctest::Approx(rl.ankle[3 * i + 2]).epsilon(1e-12));
  }
}

TEST_CASE("terrain adaptation rejects bad input") {
  FlatStep st(11);
  CHECK_THROWS_AS(adapt_to_terrain(st.phases, st.pelvis, st.ankle, NAN), ParameterError);
  std::vector<double> short_p(st.pelvis.begin(), st.pelvis.end() - 3);
  CHECK_THROWS_AS(adapt_to_terrain(st.phases, short_p, st.ankle, 0.1), ParameterError);
  std::vector<double> still(st.ankle.size(), 0.0);
  CHECK_THROWS_AS(adapt_to_terrain(st.phases, st.pelvis, still, 0.1), ParameterError);
  auto bad = st.phases;
  bad.back() = 0.9;
  CHECK_THROWS_AS(adapt_to_terrain(bad, st.pelvis, st.ankle, 0.1), ParameterError);
  TerrainAdaptationOptions o;
  o.forward = {0.0, 0.0};
  CHECK_THROWS_AS(adapt_to_terrain(st.phases, st.pelvis, st.ankle, 0.1, o), ParameterError);
}

TEST_CASE("remap_reference_height = false keeps the reference's vertical motion in time") {
  FlatStep st;  // non-uniform advance: phi' != phi
  TerrainAdaptationOptions o;
  o.remap_reference_height = false;
  auto same = adapt_to_terrain(st.phases, st.pelvis, st.ankle, 0.0, o);
  for (std::size_t i = 0; i < st.pelvis.size(); ++i) {
    CHECK(same.pelvis[i] == doctest::Approx(st.pelvis[i]).epsilon(1e-14));
    CHECK(same.ankle[i] == doctest::Approx(st.ankle[i]).epsilon(1e-14));
  }
  auto as_written = adapt_to_terrain(st.phases, st.pelvis, st.ankle, 0.0);
  double max_diff = 0;
  for (std::size_t i = 0; i < st.phases.size(); ++i)
    max_diff = std::max(max_diff, std::abs(as_written.ankle[3 * i + 2] - st.ankle[3 * i + 2]));
  CHECK(max_diff > 1e-3);  // as printed, the warp moves the ankle height even for h_t = 0
  // g is still applied at phi': end heights are the same in both readings
  auto up = adapt_to_terrain(st.phases, st.pelvis, st.ankle, 0.2, o);
  const std::size_t n = st.phases.size();
  CHECK(up.ankle[3 * (n - 1) + 2] == doctest::Approx(st.ankle[3 * (n - 1) + 2] + 0.2).epsilon(1e-12));
  const std::size_t i = 30;
  const double pa = up.ankle_remapped_phase[i];
  CHECK(up.ankle[3 * i + 2] == doctest::Approx(st.ankle[3 * i + 2] + ankle_height_offset(pa, 0.2, 0.0, 0.2)).epsilon(1e-12));
}
