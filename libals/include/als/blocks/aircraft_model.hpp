#pragma once
// The aircraft, paper eq 1: altitude per pitch command
//
//   Z(s) / δc(s) = G / (s (1 + τ1 s)(1 + τ2 s))
//
// as the ODE  τ1 τ2 z⃛ + (τ1 + τ2) z̈ + ż = G (δc + w)  in the states
// x = [z, ż, z̈], turbulence w added at the input (Figure 1). One step
// integrates x over [t, t + Δt] by classical RK4 with δc + w held
// (model.md, step 6). The same block is the noise-rejection filter's onboard
// model copy, driven by δc alone.
//
// A template on the value type T of the state and input (lanes.hpp):
// AircraftModel is the double one; with lanes, each lane flies its own input
// through one Params shared by every lane, or through its own (the
// Monte-Carlo campaign's dispersed aircraft).

#include <span>

#include <Eigen/Core>

#include "als/blocks/lanes.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/rk4.hpp"

namespace als {

struct AircraftModelParams {
  double gain_m_per_rad_s{5.0};  //!< G: climb rate per unit pitch command at DC [m/(s·rad)]
  double tau1_s{1.0};            //!< τ1, first time constant [s]
  double tau2_s{1.4};            //!< τ2, second time constant [s]
  //! Throws ParameterError unless G > 0 and 0 < τ1, τ2 <= 1000 s.
  void validate() const;
  bool operator==(const AircraftModelParams&) const = default;
};

template <class T>
class AircraftModelT {
 public:
  using Params = AircraftModelParams;

  //! x = [z [m], ż [m/s], z̈ [m/s²]]
  using State = Eigen::Matrix<T, 3, 1>;

  AircraftModelT() : AircraftModelT(Params{}, 0.05) {}
  //! Validates params and dt_s (0 < Δt <= 10 s); throws ParameterError.
  AircraftModelT(const Params& params, double dt_s)
      : params_((params.validate(), params)),
        dt_s_(dt_s),
        gain_(params.gain_m_per_rad_s),
        tau_sum_(params.tau1_s + params.tau2_s),
        inv_tau_product_(1.0 / (params.tau1_s * params.tau2_s)) {
    require_open_closed("dt_s", dt_s, 0.0, 10.0);
  }
  //! One Params per lane (lane_count_v<T> of them); params() is lane 0's.
  AircraftModelT(std::span<const Params> lanes, double dt_s) : AircraftModelT(first_lane<T>(lanes, "AircraftModel"), dt_s) {
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      const auto& p = lanes[l];
      p.validate();
      set_lane(gain_, l, p.gain_m_per_rad_s);
      set_lane(tau_sum_, l, p.tau1_s + p.tau2_s);
      set_lane(inv_tau_product_, l, 1.0 / (p.tau1_s * p.tau2_s));
    }
  }

  void reset() noexcept { x_ = State::Zero(); }
  void reset(const State& state) noexcept { x_ = state; }

  //! Integrates one sample with the input u = δc + w [rad] held; returns the
  //! new state at t + Δt.
  const State& step(const T& input_rad) noexcept { return advance(input_rad, dt_s_); }

  //! Integrates over h_s (one RK4 step) with the input held: the real-time
  //! simulator splits a sample where a new command arrives.
  const State& advance(const T& input_rad, double h_s) noexcept {
    x_ = rk4_step(x_, h_s, [&](const State& x) { return derivative(x, input_rad); });
    return x_;
  }

  //! ẋ for the state x and the held input u [rad].
  State derivative(const State& x, const T& input_rad) const noexcept {
    //   z⃛ = (G u − ż − (τ1 + τ2) z̈) / (τ1 τ2)          (eq 1)
    return State(x[1], x[2], (gain_ * input_rad - x[1] - tau_sum_ * x[2]) * inv_tau_product_);
  }

  const State& state() const noexcept { return x_; }
  T altitude_m() const noexcept { return x_[0]; }
  T climb_rate_m_s() const noexcept { return x_[1]; }
  T vertical_acc_m_s2() const noexcept { return x_[2]; }
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  Params params_;
  double dt_s_;
  T gain_;
  T tau_sum_;
  T inv_tau_product_;
  State x_{State::Zero()};
};

using AircraftModel = AircraftModelT<double>;

}  // namespace als
