#include "asiswalk/gait/cubic_spline.hpp"

#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

namespace {

void check_end(const SplineEnd& e, const char* name) {
  if (e.kind == SplineEnd::Kind::Clamped && !std::isfinite(e.slope))
    throw ParameterError(name, "clamped end slope is not finite");
}

inline double eval_segment(const double* c, double t, int order) {
  switch (order) {
    case 0: return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
    case 1: return c[1] + t * (2.0 * c[2] + t * 3.0 * c[3]);
    default: return 2.0 * c[2] + 6.0 * c[3] * t;
  }
}

}  // namespace

CubicSpline fit_cubic_spline(ConstDoubles knots, ConstDoubles values,
                             const CubicSplineOptions& options) {
  require_phase_grid(knots, "knots", 2);
  if (values.size != knots.size)
    throw ParameterError("values", "has " + std::to_string(values.size) + " entries for " +
                                       std::to_string(knots.size) + " knots");
  require_finite(values, "values");
  check_end(options.start, "start");
  check_end(options.end, "end");

  const std::size_t k = knots.size, n = k - 1;  // n segments
  // Moments M_i = S''(knot_i) from the tridiagonal system (sub a, diag b, super c, rhs r).
  std::vector<double> a(k, 0.0), b(k, 0.0), c(k, 0.0), r(k, 0.0), h(n), slope(n);
  for (std::size_t i = 0; i < n; ++i) {
    h[i] = knots[i + 1] - knots[i];
    slope[i] = (values[i + 1] - values[i]) / h[i];
  }
  if (options.start.kind == SplineEnd::Kind::Natural) {
    b[0] = 1.0;
  } else {  // 2 h0 M0 + h0 M1 = 6 (slope0 - s)
    b[0] = 2.0 * h[0]; c[0] = h[0]; r[0] = 6.0 * (slope[0] - options.start.slope);
  }
  for (std::size_t i = 1; i < n; ++i) {
    a[i] = h[i - 1]; b[i] = 2.0 * (h[i - 1] + h[i]); c[i] = h[i];
    r[i] = 6.0 * (slope[i] - slope[i - 1]);
  }
  if (options.end.kind == SplineEnd::Kind::Natural) {
    b[n] = 1.0; a[n] = 0.0;
  } else {  // h M_{n-1} + 2 h M_n = 6 (s - slope_{n-1})
    a[n] = h[n - 1]; b[n] = 2.0 * h[n - 1]; r[n] = 6.0 * (options.end.slope - slope[n - 1]);
  }
  // Thomas algorithm (diagonally dominant: stable without pivoting).
  for (std::size_t i = 1; i < k; ++i) {
    const double m = a[i] / b[i - 1];
    b[i] -= m * c[i - 1];
    r[i] -= m * r[i - 1];
  }
  std::vector<double> M(k);
  M[n] = r[n] / b[n];
  for (std::size_t i = n; i-- > 0;) M[i] = (r[i] - c[i] * M[i + 1]) / b[i];

  CubicSpline s;
  s.knots.assign(knots.data, knots.data + k);
  s.coefficients.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    double* co = &s.coefficients[4 * i];
    co[0] = values[i];
    co[1] = slope[i] - h[i] * (2.0 * M[i] + M[i + 1]) / 6.0;
    co[2] = 0.5 * M[i];
    co[3] = (M[i + 1] - M[i]) / (6.0 * h[i]);
  }
  return s;
}

std::size_t CubicSpline::segment(double x) const {
  const std::size_t n = knots.size() - 1;
  std::size_t lo = 0, hi = n;  // find last i < n with knots[i] <= x
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (knots[mid] <= x) lo = mid; else hi = mid;
  }
  return lo;
}

double CubicSpline::operator()(double x) const {
  const std::size_t i = segment(x);
  return eval_segment(&coefficients[4 * i], x - knots[i], 0);
}

double CubicSpline::derivative(double x) const {
  const std::size_t i = segment(x);
  return eval_segment(&coefficients[4 * i], x - knots[i], 1);
}

double CubicSpline::second_derivative(double x) const {
  const std::size_t i = segment(x);
  return eval_segment(&coefficients[4 * i], x - knots[i], 2);
}

void evaluate_cubic_spline(const CubicSpline& spline, ConstDoubles xs, double* out, int order) {
  if (order < 0 || order > 2) throw ParameterError("order", "must be 0, 1 or 2");
  if (spline.knots.size() < 2) throw ParameterError("spline", "is empty (not fitted)");
  const std::size_t n = spline.knots.size() - 1;
  const double* kn = spline.knots.data();
  std::size_t i = 0;
  for (std::size_t j = 0; j < xs.size; ++j) {
    const double x = xs[j];
    if (std::isnan(x)) throw ParameterError("xs", "value " + std::to_string(j) + " is NaN");
    if (i >= n || kn[i] > x) i = spline.segment(x);   // moved backwards: search again
    while (i + 1 < n && kn[i + 1] <= x) ++i;           // sweep forwards
    out[j] = eval_segment(&spline.coefficients[4 * i], x - kn[i], order);
  }
}

}  // namespace asiswalk::gait
