#pragma once
// The paper's cost functions over a sampled response, by the trapezoid rule:
//
//   J_turb = ∫₀ᵀ x(t)² dt              (eq 12, zero command, disturbances on)
//   J_step = ∫₀ᵀ (1 − x(t))² dt        (eq 13, unit step, no disturbances)
//
// Both are integrals of a squared deviation from a target, so one function:
// ∫ (target − x)² dt.

#include <span>

namespace als {

//! ∫ (target − x(t))² dt over samples x(n) at n Δt, trapezoid rule [units²·s].
double integral_square_error(std::span<const double> x, double dt_s, double target = 0.0) noexcept;

}  // namespace als
