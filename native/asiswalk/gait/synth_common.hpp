#pragma once
// Small shared pieces of the gait-synthesis blocks (method §4.3, A7-A12):
// a read-only view over caller memory, phase-grid checks, linear interpolation
// on a phase grid and the local line fit the method uses for angular velocities.
// Phases are the normalised phase phi of one step, in [0, 1].
#include <cstddef>
#include <string>
#include <vector>

namespace asiswalk::gait {

// A read-only view of n doubles (or n rows of `stride` doubles) on the caller's memory.
struct ConstDoubles {
  const double* data = nullptr;
  std::size_t size = 0;
  ConstDoubles() = default;
  ConstDoubles(const double* d, std::size_t n) : data(d), size(n) {}
  ConstDoubles(const std::vector<double>& v) : data(v.data()), size(v.size()) {}  // NOLINT
  double operator[](std::size_t i) const { return data[i]; }
};

// A read-only view of `count` points, (count, 3) float32 row-major (walk-surface points).
struct ConstPoints {
  const float* data = nullptr;
  std::size_t count = 0;
  ConstPoints() = default;
  ConstPoints(const float* d, std::size_t n) : data(d), count(n) {}
  ConstPoints(const std::vector<float>& v) : data(v.data()), count(v.size() / 3) {}  // NOLINT
  const float* operator[](std::size_t i) const { return data + 3 * i; }
};

// Throws ParameterError(name, ...) unless every value is finite.
void require_finite(ConstDoubles values, const std::string& name);
void require_finite(double value, const std::string& name);

// Throws ParameterError unless `phases` has >= min_count finite, strictly
// increasing values.
void require_phase_grid(ConstDoubles phases, const std::string& name, std::size_t min_count = 2);

// Linear interpolation of samples (phases[i], values[i*stride + column]) at x;
// x outside [phases.front(), phases.back()] takes the end value. `hint` speeds up
// monotone sweeps (pass the previous segment index; updated in place).
double interpolate_linear(ConstDoubles phases, const double* values, std::size_t stride,
                          std::size_t column, double x, std::size_t* hint = nullptr);

// Slope of the least-squares line through the samples with phase in [lo, hi]
// (method §4.3.4: "fitting a line locally ... between phi = 0.9 and phi = 1.0").
// Throws ParameterError(name) when fewer than two samples fall in the window.
double local_line_slope(ConstDoubles phases, const double* values, std::size_t stride,
                        std::size_t column, double lo, double hi, const std::string& name);

// The uniform grid 0, 1/(n-1), ..., 1 (n >= 2).
std::vector<double> uniform_phases(std::size_t n);

constexpr double kPi = 3.14159265358979323846;
inline double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
inline double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

}  // namespace asiswalk::gait
