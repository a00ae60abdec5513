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

namespace als {

class AlphaBetaGammaFilter {
 public:
  struct Params {
    double alpha{0.6834};  //!< α, position weight [-], in (0, 2)
    double beta{0.0360};   //!< β, rate weight [-], in (0, 2)
    double gamma{0.005};   //!< γ, acceleration weight [-], in [0, 2)
    void validate() const;
  };

  struct State {
    double ze_m{0.0};             //!< ze, filtered error [m]
    double ze_rate_m_s{0.0};      //!< że, error rate [m/s]
    double ze_acc_m_s2{0.0};      //!< z̈e, error acceleration, γ-scaled (eq 6) [m/s²]
    double zstar_m_s2{0.0};       //!< z*, the intermediate of eq 5 [m/s²]
    bool operator==(const State&) const = default;
  };

  AlphaBetaGammaFilter() : AlphaBetaGammaFilter(Params{}, 0.05) {}
  AlphaBetaGammaFilter(const Params& params, double dt_s);

  void reset() noexcept { s_ = State{}; }
  void reset(const State& state) noexcept { s_ = state; }

  //! Takes the measured error e(n) [m]; returns the new state.
  const State& step(double error_m) noexcept {
    const State prev = s_;
    const double zp = prev.ze_m + dt_s_ * prev.ze_rate_m_s;                                  // eq 2
    s_.ze_m = (1.0 - alpha_) * zp + alpha_ * error_m;                                       // eq 3
    s_.ze_rate_m_s = (1.0 - beta_) * prev.ze_rate_m_s + beta_ * (error_m - prev.ze_m) * inv_dt_;  // eq 4
    s_.zstar_m_s2 = (1.0 - gamma_) * prev.zstar_m_s2 +
                    gamma_ * (s_.ze_rate_m_s - prev.ze_rate_m_s) * inv_dt_;                 // eq 5
    s_.ze_acc_m_s2 = prev.ze_acc_m_s2 + gamma_ * (s_.zstar_m_s2 - prev.zstar_m_s2);          // eq 6
    return s_;
  }

  //! The one-step prediction zp(n+1) of eq 2, what the filter expects the next
  //! error to be [m].
  double predicted_error_m() const noexcept { return s_.ze_m + dt_s_ * s_.ze_rate_m_s; }

  const State& state() const noexcept { return s_; }
  const Params& params() const noexcept { return params_; }
  double dt_s() const noexcept { return dt_s_; }

 private:
  Params params_;
  double dt_s_;
  double inv_dt_;
  double alpha_, beta_, gamma_;
  State s_{};
};

}  // namespace als
