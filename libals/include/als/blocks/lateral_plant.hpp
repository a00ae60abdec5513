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

#include <Eigen/Core>

namespace als {

struct LateralPlantParams {
  double roll_lag_s{1.0};       //!< τφ, the bank's time constant [s], in (0, 100]
  double airspeed_m_s{70.0};    //!< V [m/s], in (0, 1000]
  //! Throws ParameterError naming the field.
  void validate() const;
  bool operator==(const LateralPlantParams&) const = default;
};

class LateralPlant {
 public:
  using Params = LateralPlantParams;
  using State = Eigen::Vector3d;
  enum Index : int { kPhi, kPsi, kY };
  static constexpr int kStates = 3;

  LateralPlant() : LateralPlant(Params{}, 0.05) {}
  //! Validates params and dt_s (0 < Δt <= 10 s); throws ParameterError.
  LateralPlant(const Params& params, double dt_s);

  void reset() noexcept { x_.setZero(); }
  void reset(const State& x) noexcept { x_ = x; }
  //! One sample Δt with the bank command [rad] and the air mass's side
  //! velocity [m/s] held.
  const State& step(double bank_cmd_rad, double gust_v_m_s = 0.0) noexcept {
    return advance(bank_cmd_rad, gust_v_m_s, dt_s_);
  }
  const State& advance(double bank_cmd_rad, double gust_v_m_s, double h_s) noexcept;
  State derivative(const State& x, double bank_cmd_rad, double gust_v_m_s) const noexcept;

  const State& state() const noexcept { return x_; }
  double lateral_m() const noexcept { return x_[kY]; }
  double bank_rad() const noexcept { return x_[kPhi]; }
  double heading_rad() const noexcept { return x_[kPsi]; }
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  Params params_;
  double dt_s_;
  double inv_lag_, turn_gain_;  // 1/τφ, g/V
  State x_{State::Zero()};
};

}  // namespace als
