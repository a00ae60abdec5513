#pragma once
// The PIDDD controller with its low-pass output, paper eqs 7–9 as pinned in
// model.md. Inputs are the α-β-γ filter's estimates ze, że, z̈e.
//
//   δINT(n) = δINT(n−1) + (K0 / KI) [ze(n) + ze(n−1)] / 2 · Δt        (eq 7)
//   δ'c(n)  = K0 [KP ze(n) + KD że(n) + KDD z̈e(n)] + δINT(n)          (eq 8)
//   δc(n)   = a δc(n−1) + (1 − a) δ'c(n),  a = exp(−Δt ωc)            (eq 9)
//
// K0 over KI: KI is an integral time in seconds (model.md, eq 7). With
// integral_enabled off, eq 7 is left out (δINT stays 0): the PD+DD law the
// lateral axis flies on its type-2 plant.
//
// Beyond the paper, both off by default: a symmetric limit on δc, and
// conditional-integration anti-windup — while δc sits on the limit, the
// integrator only takes steps that move δc back off it.
//
// A template on the value type T (lanes.hpp): PidddController is the double
// one; with lanes, each lane has its own gains and ωc (the limit settings are
// shared), and the limit is applied lane by lane.

#include <span>
#include <stdexcept>

#include "als/blocks/lanes.hpp"
#include "als/blocks/low_pass_filter.hpp"
#include "als/blocks/parameter_error.hpp"

namespace als {

struct PidddParams {
  double k0_rad_per_m{0.0787};  //!< K0, encompassing gain [rad/m]
  double kp{1.0705};            //!< KP, proportional gain [-]
  double ki_s{15.0};            //!< KI, integral time [s]
  bool integral_enabled{true};  //!< eq 7 on (the paper); off: δINT stays 0
  double kd_s{1.0};             //!< KD, derivative gain [s]
  double kdd_s2{0.001};         //!< KDD, double-derivative gain [s²]
  LowPassFilterParams low_pass{};  //!< eq 9 output filter
  bool limit_enabled{false};     //!< clamp |δc| to limit_rad
  double limit_rad{0.35};        //!< command limit [rad], in (0, π/2]
  bool anti_windup{false};       //!< conditional integration at the limit
  bool operator==(const PidddParams&) const = default;
  void validate() const;
};

template <class T>
struct PidddState {
  T integral_rad{0.0};   //!< δINT [rad]
  T prev_ze_m{0.0};      //!< ze(n−1) for the trapezoid [m]
  T raw_cmd_rad{0.0};    //!< δ'c(n), before the low-pass [rad]
  T pitch_cmd_rad{0.0};  //!< δc(n), the command [rad]
  boolean<T> saturated{};  //!< δc was clamped at this step
  bool operator==(const PidddState&) const = default;
};

template <class T>
class PidddControllerT {
 public:
  using Params = PidddParams;
  using State = PidddState<T>;

  PidddControllerT() : PidddControllerT(Params{}, 0.05) {}
  PidddControllerT(const Params& params, double dt_s) : PidddControllerT(std::span<const Params>(&params, 1), dt_s) {}
  //! One Params per lane (lane_count_v<T> of them); the limit settings must agree.
  PidddControllerT(std::span<const Params> lanes, double dt_s)
      : params_((validate_lanes(lanes, dt_s), lanes[0])),
        dt_s_(dt_s),
        limit_enabled_(params_.limit_enabled),
        anti_windup_(params_.anti_windup),
        limit_(params_.limit_rad),
        low_pass_(project_lanes<lane_count_v<T>>(lanes, &Params::low_pass), dt_s) {
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      set_lane(k0_, l, lanes[l].k0_rad_per_m);
      set_lane(kp_, l, lanes[l].kp);
      set_lane(kd_, l, lanes[l].kd_s);
      set_lane(kdd_, l, lanes[l].kdd_s2);
      set_lane(k0_over_ki_, l, lanes[l].integral_enabled ? lanes[l].k0_rad_per_m / lanes[l].ki_s : 0.0);
    }
  }

  void reset() noexcept { reset(State{}); }
  void reset(const State& state) noexcept {
    s_ = state;
    low_pass_.reset(state.pitch_cmd_rad);
  }

  //! Returns δc(n) [rad].
  T step(const T& ze_m, const T& ze_rate_m_s, const T& ze_acc_m_s2) noexcept {
    const T integral_step = k0_over_ki_ * (ze_m + s_.prev_ze_m) * 0.5 * dt_s_;  // eq 7
    T integral = s_.integral_rad + integral_step;
    const T pd = k0_ * (kp_ * ze_m + kd_ * ze_rate_m_s + kdd_ * ze_acc_m_s2);
    T raw = pd + integral;                                                        // eq 8
    T cmd = low_pass_.step(raw);                                                  // eq 9
    boolean<T> saturated{};
    if (limit_enabled_) {
      saturated = (cmd > T(limit_)) | (cmd < T(-limit_));
      if (any(saturated)) {
        const T bound = if_then_else(cmd > T(0.0), T(limit_), T(-limit_));
        // Integrating further in the direction of the saturation only winds up.
        if (anti_windup_) {
          const boolean<T> hold = saturated & (integral_step * bound > T(0.0));
          integral = if_then_else(hold, s_.integral_rad, integral);
          raw = pd + integral;
        }
        cmd = if_then_else(saturated, bound, cmd);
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
  //! The parameters (of lane 0).
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  static void validate_lanes(std::span<const Params> lanes, double dt_s) {
    first_lane<T>(lanes, "PidddController");
    for (const auto& p : lanes) {
      p.validate();
      if (p.limit_enabled != lanes[0].limit_enabled || p.anti_windup != lanes[0].anti_windup ||
          p.limit_rad != lanes[0].limit_rad)
        throw std::invalid_argument("PidddController: the lanes must share limit_enabled, anti_windup, limit_rad");
    }
    require_open_closed("dt_s", dt_s, 0.0, 10.0);
  }

  Params params_;
  double dt_s_;
  T k0_{}, kp_{}, kd_{}, kdd_{}, k0_over_ki_{};
  bool limit_enabled_, anti_windup_;
  double limit_;
  LowPassFilterT<T> low_pass_;
  State s_{};
};

using PidddController = PidddControllerT<double>;

}  // namespace als
