#include "als/analysis/step_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace als {
namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// First time the normalised response u(n) = y(n)/r reaches level, interpolated.
double first_crossing(std::span<const double> y, double dt_s, double r, double level) {
  for (std::size_t n = 0; n < y.size(); ++n) {
    const double u = y[n] / r;
    if (u >= level) {
      if (n == 0) return 0.0;
      const double u0 = y[n - 1] / r;
      return (static_cast<double>(n - 1) + (level - u0) / (u - u0)) * dt_s;
    }
  }
  return kNoValue;
}

}  // namespace

StepMetrics step_metrics(std::span<const double> y, double dt_s, double reference, double band) {
  if (y.empty()) throw std::invalid_argument("step_metrics: empty response");
  if (reference == 0.0 || !std::isfinite(reference))
    throw std::invalid_argument("step_metrics: the reference must be finite and non-zero");
  StepMetrics m;
  std::size_t peak_n = 0;
  for (std::size_t n = 1; n < y.size(); ++n)
    if (y[n] / reference > y[peak_n] / reference) peak_n = n;
  m.peak = y[peak_n];
  m.time_to_peak_s = static_cast<double>(peak_n) * dt_s;
  m.overshoot_pct = (m.peak - reference) / reference * 100.0;
  const double t10 = first_crossing(y, dt_s, reference, 0.1);
  const double t90 = first_crossing(y, dt_s, reference, 0.9);
  m.rise_10_90_s = t90 - t10;
  m.rise_0_100_s = first_crossing(y, dt_s, reference, 1.0);

  // The first sample of the final stretch inside the band (model.md reads
  // settling off the samples, without interpolation).
  auto outside = [&](std::size_t n) { return std::abs(y[n] / reference - 1.0) > band; };
  std::size_t last_out = y.size();
  for (std::size_t n = y.size(); n-- > 0;)
    if (outside(n)) { last_out = n; break; }
  if (last_out == y.size()) m.settling_s = 0.0;
  else if (last_out + 1 == y.size()) m.settling_s = kNoValue;  // not settled within the record
  else m.settling_s = static_cast<double>(last_out + 1) * dt_s;
  m.steady_state_error = reference - y.back();
  return m;
}

}  // namespace als
