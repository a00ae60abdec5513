#pragma once
// The α-β-γ tracking filter, paper eqs 2–6 as pinned in model.md. It filters
// the position error e(n) = r(n) − x(n) and estimates its first two
// derivatives:
//
//   zp(n)  = ze(n−1) + Δt że(n−1)                              (eq 2)
//   ze(n)  = (1 − α) zp(n) + α e(n)                            (eq 3)
//   że(n)  = (1 − β) że(n−1) + β [e(n) − ze(n−1)] / Δt         (eq 4)
//   z*(n)  = (1 − γ) z*(n−1) + γ [że(n) − że(n−1)] / Δt        (eq 5)
//   z̈e(n)  = z̈e(n−1) + γ [z*(n) − z*(n−1)]                    (eq 6)
//
// All states start at zero (the paper's start), so z̈e = γ z* throughout: the
// "acceleration" output is the paper's, scaled by γ. α, β, γ are per-sample
// gains, which is why Δt belongs to the parameter set.
//
// A template on the value type T (lanes.hpp): AlphaBetaGammaFilter is the
// double one; with lanes, each lane has its own α, β, γ.

#include <span>

#include "als/blocks/lanes.hpp"
#include "als/blocks/parameter_error.hpp"

namespace als {

struct AlphaBetaGammaParams {
  double alpha{0.6834};  //!< α, position weight [-], in (0, 2)
  double beta{0.0360};   //!< β, rate weight [-], in (0, 2)
  double gamma{0.005};   //!< γ, acceleration weight [-], in [0, 2)
  bool operator==(const AlphaBetaGammaParams&) const = default;
  void validate() const;
};

template <class T>
struct AlphaBetaGammaState {
  T ze_m{0.0};             //!< ze, filtered error [m]
  T ze_rate_m_s{0.0};      //!< że, error rate [m/s]
  T ze_acc_m_s2{0.0};      //!< z̈e, error acceleration, γ-scaled (eq 6) [m/s²]
  T zstar_m_s2{0.0};       //!< z*, the intermediate of eq 5 [m/s²]
  bool operator==(const AlphaBetaGammaState&) const = default;
};

template <class T>
class AlphaBetaGammaFilterT {
 public:
  using Params = AlphaBetaGammaParams;
  using State = AlphaBetaGammaState<T>;

  AlphaBetaGammaFilterT() : AlphaBetaGammaFilterT(Params{}, 0.05) {}
  AlphaBetaGammaFilterT(const Params& params, double dt_s)
      : AlphaBetaGammaFilterT(std::span<const Params>(&params, 1), dt_s) {}
  //! One Params per lane (lane_count_v<T> of them).
  AlphaBetaGammaFilterT(std::span<const Params> lanes, double dt_s)
      : params_(first_lane<T>(lanes, "AlphaBetaGammaFilter")), dt_s_(dt_s), inv_dt_(1.0 / dt_s) {
    for (const auto& p : lanes) p.validate();
    require_open_closed("dt_s", dt_s, 0.0, 10.0);
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      set_lane(alpha_, l, lanes[l].alpha);
      set_lane(beta_, l, lanes[l].beta);
      set_lane(gamma_, l, lanes[l].gamma);
    }
  }

  void reset() noexcept { s_ = State{}; }
  void reset(const State& state) noexcept { s_ = state; }

  //! Takes the measured error e(n) [m]; returns the new state.
  const State& step(const T& error_m) noexcept {
    const State prev = s_;
    const T zp = prev.ze_m + dt_s_ * prev.ze_rate_m_s;                                       // eq 2
    s_.ze_m = (1.0 - alpha_) * zp + alpha_ * error_m;                                       // eq 3
    s_.ze_rate_m_s = (1.0 - beta_) * prev.ze_rate_m_s + beta_ * (error_m - prev.ze_m) * inv_dt_;  // eq 4
    s_.zstar_m_s2 = (1.0 - gamma_) * prev.zstar_m_s2 +
                    gamma_ * (s_.ze_rate_m_s - prev.ze_rate_m_s) * inv_dt_;                 // eq 5
    s_.ze_acc_m_s2 = prev.ze_acc_m_s2 + gamma_ * (s_.zstar_m_s2 - prev.zstar_m_s2);          // eq 6
    return s_;
  }

  //! The one-step prediction zp(n+1) of eq 2, what the filter expects the next
  //! error to be [m].
  T predicted_error_m() const noexcept { return s_.ze_m + dt_s_ * s_.ze_rate_m_s; }

  const State& state() const noexcept { return s_; }
  //! The parameters (of lane 0).
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  Params params_;
  double dt_s_;
  double inv_dt_;
  T alpha_{}, beta_{}, gamma_{};
  State s_{};
};

using AlphaBetaGammaFilter = AlphaBetaGammaFilterT<double>;

}  // namespace als
