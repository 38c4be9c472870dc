#include "asiswalk/gait/synth_common.hpp"

#include <cmath>

#include "asiswalk/error.hpp"

namespace asiswalk::gait {

void require_finite(ConstDoubles values, const std::string& name) {
  for (std::size_t i = 0; i < values.size; ++i)
    if (!std::isfinite(values[i]))
      throw ParameterError(name, "value " + std::to_string(i) + " is not finite");
}

void require_finite(double value, const std::string& name) {
  if (!std::isfinite(value)) throw ParameterError(name, "is not finite");
}

void require_phase_grid(ConstDoubles phases, const std::string& name, std::size_t min_count) {
  if (phases.size < min_count)
    throw ParameterError(name, "needs at least " + std::to_string(min_count) + " phases, got " +
                                   std::to_string(phases.size));
  require_finite(phases, name);
  for (std::size_t i = 1; i < phases.size; ++i)
    if (!(phases[i] > phases[i - 1]))
      throw ParameterError(name, "phases must be strictly increasing (index " +
                                     std::to_string(i) + ")");
}

double interpolate_linear(ConstDoubles phases, const double* values, std::size_t stride,
                          std::size_t column, double x, std::size_t* hint) {
  const std::size_t n = phases.size;
  if (x <= phases[0]) return values[column];
  if (x >= phases[n - 1]) return values[(n - 1) * stride + column];
  std::size_t i = hint ? *hint : 0;
  if (i >= n - 1 || phases[i] > x) i = 0;
  while (i + 2 < n && phases[i + 1] <= x) ++i;  // phases[i] <= x < phases[i+1]
  if (hint) *hint = i;
  const double t = (x - phases[i]) / (phases[i + 1] - phases[i]);
  const double a = values[i * stride + column], b = values[(i + 1) * stride + column];
  return a + t * (b - a);
}

double local_line_slope(ConstDoubles phases, const double* values, std::size_t stride,
                        std::size_t column, double lo, double hi, const std::string& name) {
  const double eps = 1e-12;
  double sx = 0, sy = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < phases.size; ++i) {
    if (phases[i] < lo - eps || phases[i] > hi + eps) continue;
    sx += phases[i];
    sy += values[i * stride + column];
    ++n;
  }
  if (n < 2)
    throw ParameterError(name, "fewer than two samples with phase in [" + std::to_string(lo) +
                                   ", " + std::to_string(hi) + "] for the line fit");
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;  // centred sums: exact for a line, stable near phi = 1
  for (std::size_t i = 0; i < phases.size; ++i) {
    if (phases[i] < lo - eps || phases[i] > hi + eps) continue;
    const double dx = phases[i] - mx;
    sxx += dx * dx;
    sxy += dx * (values[i * stride + column] - my);
  }
  return sxy / sxx;
}

std::vector<double> uniform_phases(std::size_t n) {
  if (n < 2) throw ParameterError("frame_count", "needs at least 2 phases");
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<double>(i) / static_cast<double>(n - 1);
  p[n - 1] = 1.0;
  return p;
}

}  // namespace asiswalk::gait
