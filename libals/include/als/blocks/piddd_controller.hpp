#pragma once
// The PIDDD controller with its low-pass output, paper eqs 7–9 as pinned in
// model.md. Inputs are the α-β-γ filter's estimates ze, że, z̈e.
//
//   δINT(n) = δINT(n−1) + (K0 / KI) [ze(n) + ze(n−1)] / 2 · Δt        (eq 7)
//   δ'c(n)  = K0 [KP ze(n) + KD że(n) + KDD z̈e(n)] + δINT(n)          (eq 8)
//   δc(n)   = a δc(n−1) + (1 − a) δ'c(n),  a = exp(−Δt ωc)            (eq 9)
//
// K0 over KI: KI is an integral time in seconds (model.md, eq 7).
//
// Beyond the paper, both off by default: a symmetric limit on δc, and
// conditional-integration anti-windup — while δc sits on the limit, the
// integrator only takes steps that move δc back off it.

#include "als/blocks/low_pass_filter.hpp"

namespace als {

class PidddController {
 public:
  struct Params {
    double k0_rad_per_m{0.0787};  //!< K0, encompassing gain [rad/m]
    double kp{1.0705};            //!< KP, proportional gain [-]
    double ki_s{15.0};            //!< KI, integral time [s]
    double kd_s{1.0};             //!< KD, derivative gain [s]
    double kdd_s2{0.001};         //!< KDD, double-derivative gain [s²]
    LowPassFilter::Params low_pass{};  //!< eq 9 output filter
    bool limit_enabled{false};     //!< clamp |δc| to limit_rad
    double limit_rad{0.35};        //!< command limit [rad], in (0, π/2]
    bool anti_windup{false};       //!< conditional integration at the limit
    void validate() const;
  };

  struct State {
    double integral_rad{0.0};   //!< δINT [rad]
    double prev_ze_m{0.0};      //!< ze(n−1) for the trapezoid [m]
    double raw_cmd_rad{0.0};    //!< δ'c(n), before the low-pass [rad]
    double pitch_cmd_rad{0.0};  //!< δc(n), the command [rad]
    bool saturated{false};      //!< δc was clamped at this step
    bool operator==(const State&) const = default;
  };

  PidddController() : PidddController(Params{}, 0.05) {}
  PidddController(const Params& params, double dt_s);

  void reset() noexcept { reset(State{}); }
  void reset(const State& state) noexcept {
    s_ = state;
    low_pass_.reset(state.pitch_cmd_rad);
  }

  //! Returns δc(n) [rad].
  double step(double ze_m, double ze_rate_m_s, double ze_acc_m_s2) noexcept {
    const double integral_step = k0_over_ki_ * (ze_m + s_.prev_ze_m) * 0.5 * dt_s_;  // eq 7
    double integral = s_.integral_rad + integral_step;
    const double pd = k0_ * (kp_ * ze_m + kd_ * ze_rate_m_s + kdd_ * ze_acc_m_s2);
    double raw = pd + integral;                                                        // eq 8
    double cmd = low_pass_.step(raw);                                                  // eq 9
    bool saturated = false;
    if (limit_enabled_) {
      if (cmd > limit_ || cmd < -limit_) {
        saturated = true;
        const double bound = cmd > 0.0 ? limit_ : -limit_;
        // Integrating further in the direction of the saturation only winds up.
        if (anti_windup_ && integral_step * bound > 0.0) {
          integral = s_.integral_rad;
          raw = pd + integral;
        }
        cmd = bound;
        low_pass_.reset(cmd);
      }
    }
    s_.integral_rad = integral;
    s_.prev_ze_m = ze_m;
    s_.raw_cmd_rad = raw;
    s_.pitch_cmd_rad = cmd;
    s_.saturated = saturated;
    return cmd;
  }

  const State& state() const noexcept { return s_; }
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  Params params_;
  double dt_s_;
  double k0_, kp_, kd_, kdd_, k0_over_ki_;
  bool limit_enabled_, anti_windup_;
  double limit_;
  LowPassFilter low_pass_;
  State s_{};
};

}  // namespace als
