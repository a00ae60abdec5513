#pragma once
// The airframe with the inner loops its autopilot closes when coupled to the
// ground: what the ground's pitch command actually flies.
//
//   data-link coupler     θ̇c = ṙ sat₁((sat_θ(δc) − θc) / (ṙ τc))   (rate ṙ, lag τc below)
//   pitch-attitude hold   δe_c = kθ (θ − θc) + kq q + ki ∫(θ − θc) dt
//   elevator actuator     δė = sat_ṙ((sat_δ(δe_c) − δe) / τa)
//   autothrottle (on/off) T_c = −m (ku ua + kui ∫ua dt),  ua = u − ug (airspeed)
//   engine                Ṫ = (sat_T(T_c) − T) / τe
//   airframe              ẋ = A x + B [δe, T, ug, wg]   (longitudinal_airframe.hpp)
//
// δc is the ground's pitch command, taken as the pitch attitude about trim
// [rad]; the coupler bounds it (sat_θ, ±10° by default) and moves the
// attitude command θc toward it at most at ṙ (3°/s), with a first-order lag
// τc where the step is smaller than ṙ τc. ug, wg are the air mass's velocity
// along the stability x (forward) and z (down) axes [m/s]: the airframe's
// forces act on the air-relative velocity, the kinematics (h) on the inertial
// one. sat_δ, sat_ṙ and sat_T are the elevator's position and rate limits
// and the engines' idle and maximum thrust; each integrator stops while the
// command it feeds is held at a limit in the direction it would grow
// (anti-windup). Without the autothrottle the thrust stays at trim and the
// phugoid is the airframe's own.
//
// One derivative() is the model: step() integrates it by RK4 over Δt with
// the inputs held, and linearize() probes it (limits inactive) for the
// linear system the ground sees, input θc, so the analysis and the
// simulation cannot disagree.

#include <Eigen/Core>

#include "als/airframe/longitudinal_airframe.hpp"
#include "als/airframe/state_space.hpp"

namespace als {

struct CoupledAirframeParams {
  LongitudinalAirframeParams airframe{};
  double pitch_cmd_limit_rad{10.0 * kDegree_rad};      //!< |δc| the coupler passes, about trim [rad], in (0, π/4]
  double pitch_cmd_rate_limit_rad_s{3.0 * kDegree_rad};  //!< ṙ, the attitude command's rate [rad/s], in (0, 1]
  double pitch_cmd_lag_s{0.05};                        //!< τc, the coupler's lag below the rate limit [s], in (0, 2]
  double pitch_gain{2.5};                  //!< kθ [rad elevator per rad pitch], in [0, 20]
  double pitch_rate_gain_s{2.0};           //!< kq [rad elevator per rad/s], in [0, 20]
  double pitch_integral_gain_1_s{0.6};     //!< ki [rad elevator per rad s], in [0, 20]
  double elevator_lag_s{0.1};              //!< τa, actuator time constant [s], in (0, 2]
  double elevator_limit_rad{20.0 * kDegree_rad};       //!< |δe| limit about trim [rad], in (0, π/4]
  double elevator_rate_limit_rad_s{30.0 * kDegree_rad};  //!< |δė| limit [rad/s], in (0, 10]
  bool autothrottle{true};                 //!< hold the trim airspeed with thrust
  double speed_gain_1_s{0.2};              //!< ku [(m/s²) per (m/s)], in [0, 10]
  double speed_integral_gain_1_s2{0.02};   //!< kui [(m/s²) per m], in [0, 10]
  double engine_lag_s{1.5};                //!< τe, spool-up time constant [s], in (0, 20]
  double thrust_idle_n{40'000.0};          //!< idle thrust, all engines [N], >= 0
  double thrust_max_n{820'000.0};          //!< maximum thrust, all engines [N], > the trim thrust
  //! Throws ParameterError naming the field; the trim thrust must lie
  //! between idle and maximum.
  void validate() const;
  bool operator==(const CoupledAirframeParams&) const = default;
};

//! The thrust the trim needs: CD q̄S + m g sin θ0 [N].
double trim_thrust_n(const LongitudinalAirframeParams& p);

class CoupledAirframe {
 public:
  using Params = CoupledAirframeParams;
  //! x = [u [m/s], w [m/s], q [rad/s], θ [rad], h [m], δe [rad], ∫(θ − θc) [rad s],
  //!      T [N], ∫ua [m], θc [rad]], every one a perturbation from trim.
  static constexpr int kStates = 10;
  using State = Eigen::Matrix<double, kStates, 1>;
  //! Indices into State.
  enum Index : int { kU, kW, kQ, kTheta, kH, kElevator, kPitchIntegral, kThrust, kSpeedIntegral, kPitchCommand };
  //! The inputs held over a step.
  struct Input {
    double pitch_cmd_rad{0.0};  //!< δc, the ground's command: the attitude about trim [rad]
    double gust_u_m_s{0.0};     //!< ug, the air mass along x (forward) [m/s]
    double gust_w_m_s{0.0};     //!< wg, the air mass along z (down) [m/s]
  };

  CoupledAirframe() : CoupledAirframe(Params{}, 0.05) {}
  //! Validates params and dt_s (0 < Δt <= 10 s); throws ParameterError.
  CoupledAirframe(const Params& params, double dt_s);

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
  double altitude_m() const noexcept { return x_[kH]; }
  double pitch_rad() const noexcept { return x_[kTheta]; }
  //! θc, the attitude command the coupler passed [rad]
  double pitch_cmd_rad() const noexcept { return x_[kPitchCommand]; }
  //! ua = u − ug of the last input [m/s]
  double airspeed_m_s() const noexcept { return x_[kU] - last_.gust_u_m_s; }
  //! ḣ [m/s] and ḧ [m/s²] at the state, with the last input held.
  double climb_rate_m_s() const noexcept;
  double vertical_acc_m_s2() const noexcept;
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }
  //! The airframe alone (longitudinal_model of params().airframe) with the
  //! gust inputs added: inputs elevator_rad, thrust_n, gust_u_m_s, gust_w_m_s.
  const StateSpace& airframe() const noexcept { return airframe_; }
  //! The loop the ground sees: derivative() linearised about trim with the
  //! limits inactive. Inputs pitch_cmd_rad, gust_u_m_s, gust_w_m_s; outputs
  //! h_m, theta_rad, airspeed_m_s, elevator_rad, thrust_n, alpha_rad,
  //! gamma_rad, hdot_m_s.
  StateSpace linearize() const;

 private:
  Params params_;
  double dt_s_;
  double thrust_low_n_, thrust_high_n_;  // the engines' limits about trim
  StateSpace airframe_;
  // [A B] of the airframe with its gust inputs, column-major (ab_[j] is
  // column j): ẋ[0..4] = Σ_j ab_[j] v[j], v = [u, w, q, θ, h, δe, T, ug, wg].
  static constexpr int kAirframeInputs = 9;
  double ab_[kAirframeInputs][5];
  double inv_cmd_band_, inv_elevator_lag_, inv_engine_lag_;  // 1/(ṙ τc), 1/τa, 1/τe
  State x_{State::Zero()};
  Eigen::Matrix<double, 1, 5> hdot_row_;  // ḣ = hdot_row_ x[0..4] (the airframe's output)
  Input last_{};
};

//! The airframe's state space with the gust inputs gust_u_m_s, gust_w_m_s
//! appended: the air-relative velocity in the aerodynamic terms.
StateSpace with_gust_inputs(const StateSpace& airframe, const LongitudinalAirframeParams& p);

}  // namespace als
