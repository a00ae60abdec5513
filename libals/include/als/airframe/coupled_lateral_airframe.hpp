#pragma once
// The airframe's lateral-directional axis with the inner loops its autopilot
// closes when coupled to the ground: what the ground's bank command flies
// (inner_loop_laws.hpp for the coupler and actuator laws):
//
//   data-link coupler   φ̇c = ṗ sat₁((sat_φ(φg) − φc) / (ṗ τc))   (±25°, 5°/s by default)
//   bank-attitude hold  δa_c = kφ (φc − φ) − kp p
//   aileron actuator    δȧ = sat_ṙ((sat_δ(δa_c) − δa) / τa)
//   yaw damper          δr_c = kr (r − r_w),  ṙ_w = (r − r_w) / τw   (washed out:
//                       a steady turn's yaw rate passes, the Dutch roll's is damped)
//   rudder actuator     δṙ = sat_ṙ((sat_δ(δr_c) − δr) / τr)
//   airframe            ẋ = A x + B [δa, δr, vg]   (lateral_airframe.hpp)
//
// φg is the ground's bank command [rad]; vg the air mass's velocity to the
// right (a crosswind from the left, the Dryden v gust) [m/s]: the airframe
// weathercocks into it and crabs (ψ = −vg / U in a steady crosswind with the
// wings level), the ground's loop holding the course.
//
// One derivative() is the model: step() integrates it by RK4 with the inputs
// held, and linearize() probes it (limits inactive) for the linear system the
// ground sees, input φg.

#include <Eigen/Core>

#include "als/airframe/lateral_airframe.hpp"
#include "als/airframe/state_space.hpp"

namespace als {

struct CoupledLateralAirframeParams {
  LateralAirframeParams airframe{};
  double bank_cmd_limit_rad{25.0 * kDegree_rad};        //!< |φg| the coupler passes [rad], in (0, π/3]
  double bank_cmd_rate_limit_rad_s{5.0 * kDegree_rad};  //!< ṗ, the bank command's rate [rad/s], in (0, 1]
  double bank_cmd_lag_s{0.05};                          //!< τc, the coupler's lag below the rate limit [s], in (0, 2]
  double bank_gain{5.0};                 //!< kφ [rad aileron per rad bank], in [0, 20]
  double roll_rate_gain_s{3.0};          //!< kp [rad aileron per rad/s], in [0, 20]
  double aileron_lag_s{0.1};             //!< τa [s], in (0, 2]
  double aileron_limit_rad{20.0 * kDegree_rad};         //!< |δa| [rad], in (0, π/4]
  double aileron_rate_limit_rad_s{30.0 * kDegree_rad};  //!< |δȧ| [rad/s], in (0, 10]
  double yaw_damper_gain_s{2.0};         //!< kr [rad rudder per rad/s], in [0, 20]
  double yaw_damper_washout_s{3.0};      //!< τw [s], in (0, 60]
  double rudder_lag_s{0.1};              //!< τr [s], in (0, 2]
  double rudder_limit_rad{15.0 * kDegree_rad};          //!< |δr| [rad], in (0, π/4]
  double rudder_rate_limit_rad_s{30.0 * kDegree_rad};   //!< |δṙ| [rad/s], in (0, 10]
  //! Throws ParameterError naming the field.
  void validate() const;
  bool operator==(const CoupledLateralAirframeParams&) const = default;
};

class CoupledLateralAirframe {
 public:
  using Params = CoupledLateralAirframeParams;
  //! x = [v [m/s], p [rad/s], r [rad/s], φ [rad], ψ [rad], y [m], δa [rad],
  //!      δr [rad], r_w [rad/s], φc [rad]], every one a perturbation from trim.
  static constexpr int kStates = 10;
  using State = Eigen::Matrix<double, kStates, 1>;
  enum Index : int { kV, kP, kR, kPhi, kPsi, kY, kAileron, kRudder, kYawWashout, kBankCommand };
  struct Input {
    double bank_cmd_rad{0.0};  //!< φg, the ground's command [rad]
    double gust_v_m_s{0.0};    //!< vg, the air mass to the right [m/s]
  };

  CoupledLateralAirframe() : CoupledLateralAirframe(Params{}, 0.05) {}
  //! Validates params and dt_s (0 < Δt <= 10 s); throws ParameterError.
  CoupledLateralAirframe(const Params& params, double dt_s);

  void reset() noexcept { reset(State::Zero()); }
  void reset(const State& x) noexcept {
    x_ = x;
    last_ = {};
  }
  //! One sample Δt with the input held (RK4).
  const State& step(const Input& in) noexcept { return advance(in, dt_s_); }
  //! Over h_s with the input held (one RK4 step).
  const State& advance(const Input& in, double h_s) noexcept;
  //! ẋ at x for the held input: the model.
  State derivative(const State& x, const Input& in) const noexcept;

  const State& state() const noexcept { return x_; }
  double lateral_m() const noexcept { return x_[kY]; }
  double bank_rad() const noexcept { return x_[kPhi]; }
  double heading_rad() const noexcept { return x_[kPsi]; }
  //! β = (v − vg) / U of the last input [rad]
  double sideslip_rad() const noexcept { return (x_[kV] - last_.gust_v_m_s) / airspeed_m_s_; }
  //! ẏ [m/s] at the state.
  double lateral_rate_m_s() const noexcept { return x_[kV] + ground_speed_m_s_ * x_[kPsi]; }
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }
  //! The airframe alone (lateral_model of params().airframe).
  const StateSpace& airframe() const noexcept { return airframe_; }
  //! The loop the ground sees: derivative() linearised about trim with the
  //! limits inactive. Inputs bank_cmd_rad, gust_v_m_s; outputs y_m, phi_rad,
  //! psi_rad, beta_rad, aileron_rad, rudder_rad, ydot_m_s.
  StateSpace linearize() const;

 private:
  Params params_;
  double dt_s_;
  double airspeed_m_s_, ground_speed_m_s_;  // U, U cos θ0
  StateSpace airframe_;
  // [A B] of the airframe, column-major: ẋ[0..5] = Σ_j ab_[j] v[j],
  // v = [v, p, r, φ, ψ, y, δa, δr, vg].
  static constexpr int kAirframeInputs = 9;
  double ab_[kAirframeInputs][6];
  double inv_cmd_band_, inv_aileron_lag_, inv_rudder_lag_, inv_washout_;
  State x_{State::Zero()};
  Input last_{};
};

}  // namespace als
