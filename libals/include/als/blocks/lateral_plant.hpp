#pragma once
// The paper's plant's lateral counterpart: as eq 1 reduces the aircraft to
// altitude per pitch command, this reduces it to lateral position per bank
// command, a coordinated turn flown by an attitude loop of lag τφ:
//
//   φ̇ = (φc − φ) / τφ        the bank follows the command
//   ψ̇ = g φ / V              a level coordinated turn (small angles)
//   ẏ = V ψ + vg             heading through the air mass, drifted by it
//
//   Y(s) / φc(s) = g / (s² (1 + τφ s))
//
// y [m] right of the approach course, ψ [rad] the heading right of it, φ
// [rad] right wing down, vg [m/s] the air mass's velocity to the right (a
// crosswind from the left): held by the ground's loop, the aircraft crabs
// into it (ψ = −vg / V). States x = [φ, ψ, y]; one step integrates them over
// Δt by RK4 with φc and vg held. The step allocates, throws and logs nothing.
//
// A template on the value type T (lanes.hpp): LateralPlant is the double
// one; with lanes, each lane flies its own command and air through the one
// Params.

#include <Eigen/Core>

#include "als/blocks/lanes.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/rk4.hpp"
#include "als/units.hpp"

namespace als {

struct LateralPlantParams {
  double roll_lag_s{1.0};       //!< τφ, the bank's time constant [s], in (0, 100]
  double airspeed_m_s{70.0};    //!< V [m/s], in (0, 1000]
  //! Throws ParameterError naming the field.
  void validate() const;
  bool operator==(const LateralPlantParams&) const = default;
};

template <class T>
class LateralPlantT {
 public:
  using Params = LateralPlantParams;
  using State = Eigen::Matrix<T, 3, 1>;
  enum Index : int { kPhi, kPsi, kY };
  static constexpr int kStates = 3;

  LateralPlantT() : LateralPlantT(Params{}, 0.05) {}
  //! Validates params and dt_s (0 < Δt <= 10 s); throws ParameterError.
  LateralPlantT(const Params& params, double dt_s)
      : params_((params.validate(), params)),
        dt_s_(dt_s),
        inv_lag_(1.0 / params.roll_lag_s),
        turn_gain_(kStandardGravity_m_s2 / params.airspeed_m_s) {
    require_open_closed("dt_s", dt_s, 0.0, 10.0);
  }

  void reset() noexcept { x_ = State::Zero(); }
  void reset(const State& x) noexcept { x_ = x; }
  //! Lock-on: wings level at y [m], crabbed into the air mass's side
  //! velocity vg [m/s] (ψ = −vg / V) plus the heading error [rad].
  void lock_on(const T& lateral_m, const T& heading_error_rad, const T& gust_v_m_s) noexcept {
    x_ = State(T(0.0), -gust_v_m_s / params_.airspeed_m_s + heading_error_rad, lateral_m);
  }
  //! One sample Δt with the bank command [rad] and the air mass's side
  //! velocity [m/s] held.
  const State& step(const T& bank_cmd_rad, const T& gust_v_m_s = T(0.0)) noexcept {
    return advance(bank_cmd_rad, gust_v_m_s, dt_s_);
  }
  const State& advance(const T& bank_cmd_rad, const T& gust_v_m_s, double h_s) noexcept {
    x_ = rk4_step(x_, h_s, [&](const State& x) { return derivative(x, bank_cmd_rad, gust_v_m_s); });
    return x_;
  }
  State derivative(const State& x, const T& bank_cmd_rad, const T& gust_v_m_s) const noexcept {
    return State((bank_cmd_rad - x[kPhi]) * inv_lag_, turn_gain_ * x[kPhi], params_.airspeed_m_s * x[kPsi] + gust_v_m_s);
  }

  const State& state() const noexcept { return x_; }
  T lateral_m() const noexcept { return x_[kY]; }
  T bank_rad() const noexcept { return x_[kPhi]; }
  T heading_rad() const noexcept { return x_[kPsi]; }
  //! ẏ [m/s] at the state with the air mass's side velocity vg.
  T lateral_rate_m_s(const T& gust_v_m_s) const noexcept { return params_.airspeed_m_s * x_[kPsi] + gust_v_m_s; }
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  Params params_;
  double dt_s_;
  double inv_lag_, turn_gain_;  // 1/τφ, g/V
  State x_{State::Zero()};
};

using LateralPlant = LateralPlantT<double>;

}  // namespace als
