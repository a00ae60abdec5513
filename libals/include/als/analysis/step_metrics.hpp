#pragma once
// Properties of a sampled step response y(n) at t_n = n Δt towards the
// reference value r (model.md, "What the paper's figures mean"):
//
//   overshoot      = (max y − r) / r · 100 %
//   rise 10–90 %   = t(y first reaches 0.9 r) − t(y first reaches 0.1 r)
//   rise 0–100 %   = t(y first reaches r)
//   time to peak   = t of the sample where y is largest
//   settling       = t of the first sample after which y stays in ±band·r
//   steady error   = r − y at the last sample
//
// Level crossings are interpolated linearly between samples; the peak and
// the settling time are sample times.
// A response that never reaches a level reports NaN for that time.

#include <span>

namespace als {

struct StepMetrics {
  double overshoot_pct{0.0};      //!< [%]
  double peak{0.0};               //!< max y [units of y]
  double time_to_peak_s{0.0};     //!< [s]
  double rise_10_90_s{0.0};       //!< [s]
  double rise_0_100_s{0.0};       //!< [s]
  double settling_s{0.0};         //!< [s], NaN when not settled in the record
  double steady_state_error{0.0}; //!< r − y(N−1) [units of y]
};

//! y: the response sampled at n Δt from n = 0; reference: r ≠ 0;
//! band: the settling band as a fraction of r (0.05 for ±5 %).
StepMetrics step_metrics(std::span<const double> y, double dt_s, double reference, double band = 0.05);

}  // namespace als
