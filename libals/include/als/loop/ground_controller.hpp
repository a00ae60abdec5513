#pragma once
// The ground station's control law for one aircraft: the optional
// noise-rejection filter, the α-β-γ tracking filter and the PIDDD controller
// behind one call (model.md, "One sample, in order", steps 2–5):
//
//   p(n)  = y(n) = NRF(x(n)) with the noise-rejection filter, else x(n)
//                                                  (eqs 10–11)
//   e(n)  = r(n) − p(n)
//   ze, że, z̈e = α-β-γ(e(n))                     (eqs 2–6)
//   δc(n) = PIDDD + low-pass(ze, że, z̈e)          (eqs 7–9)
//   then the filter's onboard model flies δc(n) over [t_n, t_n + Δt]
//
// This one object runs per aircraft in als-tracker, inside ClosedLoop in
// als-study, and so in every lockstep run of als-sim. Its whole state is the
// plain value State, so it can be snapshotted, compared and restored.
//
// A template on the value type T (lanes.hpp): GroundController is the double
// one. With lanes, each lane has its own tracker and controller gains; Δt and
// the noise-rejection filter are shared.

#include <span>
#include <stdexcept>

#include "als/blocks/aircraft_model.hpp"
#include "als/blocks/alpha_beta_gamma_filter.hpp"
#include "als/blocks/lanes.hpp"
#include "als/blocks/noise_rejection_filter.hpp"
#include "als/blocks/piddd_controller.hpp"

namespace als {

struct GroundControllerParams {
  double dt_s{0.05};  //!< Δt, the sample period [s], in (0, 10]
  AlphaBetaGammaParams tracker{};
  PidddParams controller{};
  bool noise_filter_enabled{false};
  NoiseRejectionFilterParams noise_filter{};
  //! The onboard model of the noise-rejection filter [the aircraft's eq 1].
  AircraftModelParams onboard_model{};
  bool operator==(const GroundControllerParams&) const = default;
  void validate() const;
};

//! The lateral axis's ground law: the same α-β-γ filter and PIDDD on the
//! lateral deviation from the approach course, its command a bank angle
//! [rad]. Its gains (model.md, "The lateral axis") are the optimiser's for
//! the paper plant's lateral counterpart; no noise-rejection filter (its
//! onboard model is eq 1's).
GroundControllerParams default_lateral_ground();
//! The lateral law as it runs: lateral with the pitch loop's Δt (one radar
//! period for both axes).
GroundControllerParams lateral_law(const GroundControllerParams& lateral, double dt_s) noexcept;
//! Validates lateral_law(lateral, dt_s), and that it has no noise-rejection
//! filter (that filter's onboard model is eq 1, the pitch axis's). Throws
//! ParameterError or std::invalid_argument naming the field.
void validate_lateral_law(const GroundControllerParams& lateral, double dt_s);

template <class T>
struct GroundControllerState {
  AlphaBetaGammaState<T> tracker{};
  PidddState<T> controller{};
  NoiseRejectionFilterState<T> noise_filter{};
  bool operator==(const GroundControllerState&) const = default;
};

//! What one sample produced: the command and the estimates it acted on.
template <class T>
struct GroundCommand {
  T pitch_cmd_rad{0.0};     //!< δc(n) [rad]
  T position_m{0.0};        //!< p(n), the position the error used [m]
  T error_m{0.0};           //!< e(n) = r(n) − p(n) [m]
  T ze_m{0.0};              //!< filtered error ze(n) [m]
  T ze_rate_m_s{0.0};       //!< że(n) [m/s]
  T ze_acc_m_s2{0.0};       //!< z̈e(n) [m/s²]
};

template <class T>
class GroundControllerT {
 public:
  using Params = GroundControllerParams;
  using State = GroundControllerState<T>;
  using Command = GroundCommand<T>;
  static constexpr std::size_t kLanes = lane_count_v<T>;

  GroundControllerT() : GroundControllerT(Params{}) {}
  explicit GroundControllerT(const Params& params) : GroundControllerT(std::span<const Params>(&params, 1)) {}
  //! One Params per lane (lane_count_v<T> of them); they must share dt_s and
  //! the noise-rejection filter.
  explicit GroundControllerT(std::span<const Params> lanes)
      : params_((validate_lanes(lanes), lanes[0])),
        noise_filter_enabled_(params_.noise_filter_enabled),
        tracker_(project_lanes<kLanes>(lanes, &Params::tracker), params_.dt_s),
        controller_(project_lanes<kLanes>(lanes, &Params::controller), params_.dt_s),
        noise_filter_(params_.noise_filter, params_.onboard_model, params_.dt_s) {}

  //! Back to the paper's start: every state zero; the noise-rejection filter's
  //! position (and its onboard model's altitude) at initial_altitude_m, so a
  //! track that starts on an aircraft in flight does not see a false step.
  void reset(const T& initial_altitude_m = T(0.0)) noexcept {
    tracker_.reset();
    controller_.reset();
    NoiseRejectionFilterState<T> nrf{};
    nrf.filter[0] = initial_altitude_m;
    nrf.onboard_model[0] = initial_altitude_m;
    noise_filter_.reset(nrf);
  }
  void reset(const State& state) noexcept {
    tracker_.reset(state.tracker);
    controller_.reset(state.controller);
    noise_filter_.reset(state.noise_filter);
  }

  //! One sample: the radar's x(n) [m] and the command trajectory r(n) [m].
  Command step(const T& measured_altitude_m, const T& reference_m) noexcept {
    const T p = position(measured_altitude_m);
    return act(p, reference_m - p);
  }

  //! The two halves of step(), for analysis that breaks the loop at e:
  //! p(n) from x(n) (the noise-rejection filter, or x itself) ...
  T position(const T& measured_altitude_m) noexcept {
    return noise_filter_enabled_ ? noise_filter_.step(measured_altitude_m) : measured_altitude_m;  // eqs 10–11
  }
  //! ... and the control law on the error e(n), given the position p(n) it came from.
  Command act(const T& position_m, const T& error_m) noexcept {
    const auto& track = tracker_.step(error_m);                                           // eqs 2–6
    const T cmd = controller_.step(track.ze_m, track.ze_rate_m_s, track.ze_acc_m_s2);     // eqs 7–9
    if (noise_filter_enabled_) noise_filter_.drive_model(cmd);
    return Command{cmd, position_m, error_m, track.ze_m, track.ze_rate_m_s, track.ze_acc_m_s2};
  }

  //! A tick without a radar sample: the α-β-γ filter's prediction zp(n) of
  //! eq 2 stands in for the error, i.e. the position r(n) − zp(n) stands in
  //! for x(n), so the same equations run (and the noise-rejection filter
  //! blends that predicted position with its model).
  Command coast(const T& reference_m) noexcept {
    return step(reference_m - tracker_.predicted_error_m(), reference_m);
  }

  State state() const noexcept { return State{tracker_.state(), controller_.state(), noise_filter_.state()}; }
  //! The parameters (of lane 0).
  const Params& params() const noexcept { return params_; }
  const AlphaBetaGammaFilterT<T>& tracker() const noexcept { return tracker_; }
  const PidddControllerT<T>& controller() const noexcept { return controller_; }
  const NoiseRejectionFilterT<T>& noise_filter() const noexcept { return noise_filter_; }

 private:
  static void validate_lanes(std::span<const Params> lanes) {
    first_lane<T>(lanes, "GroundController");
    for (const auto& p : lanes) {
      p.validate();
      if (p.dt_s != lanes[0].dt_s || p.noise_filter_enabled != lanes[0].noise_filter_enabled ||
          !(p.noise_filter == lanes[0].noise_filter) || !(p.onboard_model == lanes[0].onboard_model))
        throw std::invalid_argument("GroundController: the lanes must share dt_s and the noise-rejection filter");
    }
  }

  Params params_;
  bool noise_filter_enabled_;
  AlphaBetaGammaFilterT<T> tracker_;
  PidddControllerT<T> controller_;
  NoiseRejectionFilterT<T> noise_filter_;
};

using GroundController = GroundControllerT<double>;

}  // namespace als
