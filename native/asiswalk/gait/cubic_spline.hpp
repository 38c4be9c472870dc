#pragma once
// Interpolating cubic spline with natural or clamped (given first derivative)
// ends: the interpolant the method uses in A8 (stance angles, swing ankle), A10
// (elevation angles) and A11 (collision-free ankle height).
//
//   knots   K strictly increasing abscissae (phases), K >= 2
//   values  K ordinates
// The spline passes through every (knot, value); its end conditions are either
// S''=0 (natural) or S'=slope (clamped). Outside [knots.front(), knots.back()]
// the end segment's cubic is continued (callers evaluate phases in [0, 1]).
#include <cstddef>
#include <vector>

#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct SplineEnd {
  enum class Kind { Natural, Clamped };
  Kind kind = Kind::Natural;  // Natural: second derivative 0; Clamped: first derivative = slope
  double slope = 0.0;         // units of values per unit of knot (only for Clamped)
  static SplineEnd natural() { return {}; }
  static SplineEnd clamped(double s) { return {Kind::Clamped, s}; }
};

struct CubicSplineOptions {
  SplineEnd start;  // condition at knots.front() (default natural)
  SplineEnd end;    // condition at knots.back()  (default natural)
};

// The fitted spline: K knots, K-1 segments, segment i is
// a + b t + c t^2 + d t^3 with t = x - knots[i], coefficients[4 i .. 4 i + 3] = a, b, c, d.
struct CubicSpline {
  std::vector<double> knots;
  std::vector<double> coefficients;

  std::size_t segment(double x) const;  // index of the segment that evaluates x
  double operator()(double x) const;    // S(x)
  double derivative(double x) const;    // S'(x)
  double second_derivative(double x) const;  // S''(x)
};

// Fits the spline. Throws ParameterError on fewer than 2 knots, knots not strictly
// increasing, mismatched sizes or non-finite numbers.
CubicSpline fit_cubic_spline(ConstDoubles knots, ConstDoubles values,
                             const CubicSplineOptions& options = {});

// out[i] = S^(order)(xs[i]) for order 0, 1 or 2; allocation-free, fastest when xs
// is sorted (segment search resumes from the previous one).
void evaluate_cubic_spline(const CubicSpline& spline, ConstDoubles xs, double* out,
                           int order = 0);

}  // namespace asiswalk::gait
