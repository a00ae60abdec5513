#pragma once
// The laws an autopilot's inner loops are made of, written once for every
// axis (coupled_airframe.hpp, coupled_lateral_airframe.hpp):
//
//   data-link coupler   ċ = ṙ sat₁((sat_L(c_g) − c) / (ṙ τ))   the ground's command c_g
//                       bounded to ±L, the attitude command c moved toward it
//                       at most at ṙ, with a first-order lag τ below ṙ τ
//   actuator            δ̇ = sat_ṙ((sat_L(δ_c) − δ) / τ)        lag τ, position
//                       and rate limits
//   anti-windup         an integrator's rate stopped while the command it
//                       feeds sits at a limit and the rate would push it further
//
// Inline and branch-light: the airframes' derivatives call them four times
// per RK4 step.

#include <algorithm>

namespace als::inner_loop {

inline double clamp(double v, double lo, double hi) noexcept { return std::min(std::max(v, lo), hi); }

//! ċ of the coupler: target c_g, its bound L, the command now c, the rate ṙ
//! and 1/(ṙ τ).
inline double coupler_rate(double target, double limit, double current, double rate, double inv_band) noexcept {
  return rate * clamp((clamp(target, -limit, limit) - current) * inv_band, -1.0, 1.0);
}

//! δ̇ of an actuator: command δ_c, position limit L, position δ, 1/τ and the
//! rate limit.
inline double actuator_rate(double command, double limit, double position, double inv_lag, double rate_limit) noexcept {
  return clamp((clamp(command, -limit, limit) - position) * inv_lag, -rate_limit, rate_limit);
}

//! The integrator's rate, or 0 while `command` sits at lo or hi and the rate
//! pushes it further (`sign`: the sign of the command's dependence on the
//! integrator).
inline double anti_windup(double rate, double command, double lo, double hi, double sign) noexcept {
  const double push = rate * sign;
  if ((command >= hi && push > 0.0) || (command <= lo && push < 0.0)) return 0.0;
  return rate;
}

}  // namespace als::inner_loop
