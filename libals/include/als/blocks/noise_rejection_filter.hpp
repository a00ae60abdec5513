#pragma once
// The model-following noise-rejection filter, paper eqs 10–11 as pinned in
// model.md:
//
//   ÿ + 2ζω ẏ + ω² y = ω² x + Φ ω² v + Ψ ω² a                    (eqs 10–11)
//
// x is the radar position, v and a are ż and z̈ of an onboard copy of the
// aircraft model driven by the pitch command δc (no turbulence). With
// Φ = 2ζ/ω and Ψ = 1/ω² and an exact model, Y = X: position reaches y from
// the radar at low frequency, rate and acceleration from the model at high
// frequency.
//
// Timing (model.md, eqs 10–11: "integrate with RK4 over each sample with
// inputs at sample n"): step(x(n)) integrates [y, ẏ] over one Δt by RK4 with
// x(n) and the onboard model's v(n), a(n) held, and its result is y(n), the
// position that replaces x(n) in sample n's error. drive_model(δc(n)) then
// flies the onboard model over [t_n, t_n + Δt]. This is the reading that
// reproduces model.md's figures for the filter (36.9 % step overshoot); the
// other one, y(n) as the state before the integration, gives 38.7 %.
//
// A template on the value type T (lanes.hpp): NoiseRejectionFilter is the
// double one; with lanes, the lanes share ω, ζ, Φ, Ψ and the onboard model.

#include <Eigen/Core>

#include "als/blocks/aircraft_model.hpp"
#include "als/blocks/lanes.hpp"
#include "als/blocks/parameter_error.hpp"

namespace als {

struct NoiseRejectionFilterParams {
  double omega_rad_s{1.0};  //!< ω, natural frequency [rad/s], in (0, 1e3]
  double zeta{0.7};         //!< ζ, damping ratio [-], in (0, 10]
  double phi_s{1.4};        //!< Φ, rate-path gain [s] (2ζ/ω for unit gain)
  double psi_s2{1.0};       //!< Ψ, acceleration-path gain [s²] (1/ω² for unit gain)
  void validate() const;
  bool operator==(const NoiseRejectionFilterParams&) const = default;
};

template <class T>
struct NoiseRejectionFilterState {
  Eigen::Matrix<T, 2, 1> filter{Eigen::Matrix<T, 2, 1>::Zero()};  //!< [y [m], ẏ [m/s]]
  typename AircraftModelT<T>::State onboard_model{AircraftModelT<T>::State::Zero()};
  bool operator==(const NoiseRejectionFilterState& o) const {
    return filter == o.filter && onboard_model == o.onboard_model;
  }
};

template <class T>
class NoiseRejectionFilterT {
 public:
  using Params = NoiseRejectionFilterParams;
  //! [y [m], ẏ [m/s]]
  using FilterState = Eigen::Matrix<T, 2, 1>;
  using State = NoiseRejectionFilterState<T>;

  NoiseRejectionFilterT() : NoiseRejectionFilterT(Params{}, AircraftModelParams{}, 0.05) {}
  //! aircraft: the onboard model's parameters (the ground's belief about the
  //! aircraft; an exact model uses the aircraft's own).
  NoiseRejectionFilterT(const Params& params, const AircraftModelParams& aircraft, double dt_s)
      : params_(params),
        dt_s_(dt_s),
        w2_(params.omega_rad_s * params.omega_rad_s),
        two_zeta_w_(2.0 * params.zeta * params.omega_rad_s),
        phi_w2_(params.phi_s * params.omega_rad_s * params.omega_rad_s),
        psi_w2_(params.psi_s2 * params.omega_rad_s * params.omega_rad_s),
        model_(aircraft, dt_s) {
    params.validate();
  }

  void reset() noexcept { reset(State{}); }
  void reset(const State& state) noexcept {
    y_ = state.filter;
    model_.reset(state.onboard_model);
  }

  //! y(n), the latest blended position [m].
  T output_m() const noexcept { return y_[0]; }

  //! Blends the radar's x(n) [m] with the onboard model's rate and
  //! acceleration over one sample; returns y(n) [m].
  T step(const T& measured_m) noexcept {
    const T v = model_.climb_rate_m_s();
    const T a = model_.vertical_acc_m_s2();
    // Forcing that is constant over the interval: ω² x + Φ ω² v + Ψ ω² a.
    const T forcing = w2_ * measured_m + phi_w2_ * v + psi_w2_ * a;
    y_ = rk4_step(y_, dt_s_, [&](const FilterState& s) {
      return FilterState(s[1], forcing - w2_ * s[0] - two_zeta_w_ * s[1]);  // eqs 10–11
    });
    return y_[0];
  }

  //! Flies the onboard model over one sample with δc(n) [rad] held.
  void drive_model(const T& pitch_cmd_rad) noexcept { model_.step(pitch_cmd_rad); }

  State state() const noexcept { return State{y_, model_.state()}; }
  const AircraftModelT<T>& onboard_model() const noexcept { return model_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double dt_s_;
  double w2_, two_zeta_w_, phi_w2_, psi_w2_;
  AircraftModelT<T> model_;
  FilterState y_{FilterState::Zero()};
};

using NoiseRejectionFilter = NoiseRejectionFilterT<double>;

}  // namespace als
