#pragma once
// The world side of the loop: one aircraft, its turbulence and the radar
// that measures it, stepped in model.md's order:
//
//   measure():  x(n) = z(n) + noise(n)                                (step 1)
//   fly(δc):    z over [t_n, t_n + Δt] by RK4 with δc(n) + w(n) held  (step 6)
//
// In real time the command changes inside a sample, when it arrives:
// begin_interval() draws w(n), advance(δc, h) integrates the pieces between
// arrivals, end_interval() closes sample n. fly() is exactly those three with
// one piece of Δt, so lockstep and the offline loop are unchanged.
//
// ClosedLoop puts a GroundController between the two; als-sim puts the
// network and als-tracker there. One implementation, so a lockstep run over
// DDS equals the offline loop.

// A template on the value type T of the aircraft's state and command
// (lanes.hpp): SimulatedAircraft is the double one. With lanes, every lane
// flies the same aircraft through the same turbulence and radar noise (one
// draw per sample, shared), each with its own command.
//
// With an airframe (airframe_choice.hpp; double only) the same steps fly
// the CoupledAirframe instead of eq 1: the command δc(n) is its pitch-attitude
// command, and begin_interval() draws the Dryden gusts of sample n at the
// aircraft's height, which act with the mean wind at that height over the
// interval (the paper's input turbulence w stays 0).
//
// With the lateral axis (lateral = true; double only) the aircraft also flies
// a bank command: the paper plant's lateral counterpart (lateral_plant.hpp)
// in the crosswind, or the airframe's lateral-directional axis in the
// crosswind and the Dryden v gust. measure_lateral() is the radar's lateral
// deviation y(n) + its own white noise (σ the radar noise's white part, a
// stream of its own); the lock-on is at the lateral offset, crabbed into the
// crosswind plus the heading error. ApproachFlight flies the same blocks in
// the same order, so a lockstep approach over DDS equals the offline one in
// both axes.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "als/blocks/aircraft_model.hpp"
#include "als/blocks/disturbances.hpp"
#include "als/blocks/lateral_plant.hpp"
#include "als/blocks/random.hpp"
#include "als/loop/airframe_choice.hpp"
#include "als/loop/airframe_flight.hpp"
#include "als/loop/reference.hpp"

namespace als {

//! Seeds of the independent random streams, derived from one master seed.
inline constexpr std::uint64_t kTurbulenceStream = 1;
inline constexpr std::uint64_t kRadarNoiseStream = 2;
inline constexpr std::uint64_t kDrydenStream = 3;
inline constexpr std::uint64_t kLateralRadarNoiseStream = 4;

struct SimulatedAircraftParams {
  double dt_s{0.05};                  //!< Δt [s]
  AircraftModelParams aircraft{};     //!< the paper's plant (airframe.model "paper")
  AirframeChoice airframe{};          //!< which aircraft, in which air
  Turbulence::Params turbulence{};
  RadarNoise::Params radar_noise{};
  bool turbulence_enabled{false};
  bool radar_noise_enabled{false};
  Reference reference{};              //!< r(t), the plan the ground flies
  double initial_altitude_m{0.0};     //!< z(0) [m]
  std::uint64_t seed{1};              //!< master seed of the disturbance streams
  //! The lateral axis (double only): flown with a bank command.
  bool lateral{false};
  double lateral_offset_m{0.0};       //!< lock-on: right of the course [m]
  double heading_error_rad{0.0};      //!< lock-on: the heading right of the crab [rad]
  double crosswind_m_s{0.0};          //!< the wind across the course, + from the right [m/s]
  void validate() const;
  bool operator==(const SimulatedAircraftParams&) const = default;
};

//! What the radar sees at t_n, before the command.
template <class T>
struct WorldMeasurement {
  std::uint64_t n{0};
  double t_s{0.0};          //!< t_n = n Δt [s]
  double reference_m{0.0};  //!< r(n) [m]
  T altitude_m{0.0};        //!< z(n) [m]
  double noise_m{0.0};      //!< noise(n) [m]
  T measured_m{0.0};        //!< x(n) [m]
};

//! The radar's lateral deviation at t_n.
struct LateralMeasurement {
  std::uint64_t n{0};
  double lateral_m{0.0};    //!< y(n), right of the course [m]
  double measured_m{0.0};   //!< y(n) + its noise [m]
};

template <class T>
class SimulatedAircraftT {
 public:
  using Params = SimulatedAircraftParams;
  using Measurement = WorldMeasurement<T>;

  SimulatedAircraftT() : SimulatedAircraftT(Params{}) {}
  explicit SimulatedAircraftT(const Params& params)
      : params_((params.validate(), params)),
        aircraft_(params.aircraft, params.dt_s),
        turbulence_(params.turbulence, params.dt_s, derive_seed(params.seed, kTurbulenceStream)),
        radar_noise_(params.radar_noise, params.dt_s, derive_seed(params.seed, kRadarNoiseStream)),
        lateral_plant_(params.airframe.lateral_plant, params.dt_s) {
    if (params.lateral && !std::is_same_v<T, double>)
      throw std::invalid_argument("SimulatedAircraft: lanes fly the pitch axis only");
    if (!params.airframe.paper()) {
      if constexpr (std::is_same_v<T, double>) {
        airframe_.emplace(params.airframe, params.dt_s, derive_seed(params.seed, kDrydenStream), params.lateral);
      } else {
        throw std::invalid_argument("SimulatedAircraft: lanes fly the paper's plant only (airframe.model \"paper\")");
      }
    }
    reset();
  }

  void reset() noexcept {
    typename AircraftModelT<T>::State x0 = AircraftModelT<T>::State::Zero();
    x0[0] = params_.initial_altitude_m;
    aircraft_.reset(x0);
    turbulence_.reset(derive_seed(params_.seed, kTurbulenceStream));
    radar_noise_.reset(derive_seed(params_.seed, kRadarNoiseStream));
    if (airframe_) airframe_->reset(params_.initial_altitude_m, derive_seed(params_.seed, kDrydenStream));
    if (params_.lateral) {
      lateral_noise_ = Xoshiro256ss(derive_seed(params_.seed, kLateralRadarNoiseStream));
      lateral_plant_.lock_on(params_.lateral_offset_m, params_.heading_error_rad, gust_v_m_s());
      if (airframe_)
        airframe_->reset_lateral(params_.lateral_offset_m, params_.heading_error_rad, params_.crosswind_m_s);
    }
    n_ = 0;
  }

  //! Sample n's measurement (step 1). Call once per sample, then fly().
  Measurement measure() noexcept {
    Measurement m;
    m.n = n_;
    m.t_s = static_cast<double>(n_) * params_.dt_s;
    m.reference_m = params_.reference.at(m.t_s);
    m.altitude_m = altitude_m();
    m.noise_m = params_.radar_noise_enabled ? radar_noise_.step() : 0.0;
    m.measured_m = m.altitude_m + m.noise_m;
    return m;
  }

  //! Sample n's lateral deviation (the lateral axis). Call once per sample.
  LateralMeasurement measure_lateral() noexcept {
    LateralMeasurement m;
    m.n = n_;
    m.lateral_m = lateral_m();
    const double noise = params_.radar_noise_enabled ? params_.radar_noise.white_sigma_m * lateral_noise_.gaussian() : 0.0;
    m.measured_m = m.lateral_m + noise;
    return m;
  }

  //! Flies δc(n) [rad] over one sample (step 6); returns the turbulence w(n) [rad].
  double fly(const T& pitch_cmd_rad) noexcept {
    const double w = begin_interval();
    advance(pitch_cmd_rad, params_.dt_s);
    end_interval();
    return w;
  }

  //! Starts the interval after measure(): draws and returns w(n) [rad]
  //! (with an airframe: draws the gusts of sample n; w(n) = 0).
  double begin_interval() noexcept {
    if (airframe_) {
      airframe_->begin_interval(params_.turbulence_enabled);
      return w_ = 0.0;
    }
    w_ = params_.turbulence_enabled ? turbulence_.step() : 0.0;
    return w_;
  }
  //! Flies δc [rad] (+ w(n)) for h_s [s] of the current interval.
  void advance(const T& pitch_cmd_rad, double h_s) noexcept {
    if constexpr (std::is_same_v<T, double>) {
      if (airframe_) {
        airframe_->advance(pitch_cmd_rad, h_s);
        return;
      }
    }
    aircraft_.advance(pitch_cmd_rad + w_, h_s);
  }
  //! ... and the bank command φc [rad] (the lateral axis) for h_s [s].
  void advance(double pitch_cmd_rad, double bank_cmd_rad, double h_s) noexcept {
    if (airframe_) {
      airframe_->advance(pitch_cmd_rad, bank_cmd_rad, h_s);
      return;
    }
    aircraft_.advance(pitch_cmd_rad + w_, h_s);
    if (params_.lateral) lateral_plant_.advance(bank_cmd_rad, gust_v_m_s(), h_s);
  }
  //! Closes sample n; the next measure() is sample n + 1.
  void end_interval() noexcept { ++n_; }
  //! Puts the aircraft at rest at altitude_m [m] (every rate zero): an
  //! aircraft on the ground, which the command no longer moves.
  void rest_at(double altitude_m) noexcept {
    if (airframe_) {
      airframe_->rest_at(altitude_m);
      return;
    }
    typename AircraftModelT<T>::State x = AircraftModelT<T>::State::Zero();
    x[0] = altitude_m;
    aircraft_.reset(x);
  }

  std::uint64_t sample_index() const noexcept { return n_; }
  //! w(n) of the current (or last) interval [rad].
  double turbulence() const noexcept { return w_; }
  //! The gusts of the current (or last) interval (an airframe's; zero otherwise).
  const Gust& gust() const noexcept { return airframe_ ? airframe_->gust() : kNoGust; }
  //! z [m], ż [m/s], z̈ [m/s²] of whichever plant flies.
  T altitude_m() const noexcept {
    if (airframe_) return T(airframe_->altitude_m());
    return aircraft_.altitude_m();
  }
  T climb_rate_m_s() const noexcept {
    if (airframe_) return T(airframe_->climb_rate_m_s());
    return aircraft_.climb_rate_m_s();
  }
  T vertical_acc_m_s2() const noexcept {
    if (airframe_) return T(airframe_->vertical_acc_m_s2());
    return aircraft_.vertical_acc_m_s2();
  }
  //! y [m] right of the course, ψ [rad] right of it (0 without the lateral axis).
  double lateral_m() const noexcept {
    if (airframe_) return airframe_->lateral_m();
    return params_.lateral ? lateral_plant_.lateral_m() : 0.0;
  }
  double heading_rad() const noexcept {
    if (airframe_) return airframe_->heading_rad();
    return params_.lateral ? lateral_plant_.heading_rad() : 0.0;
  }
  //! The paper's plant (unused with an airframe).
  const AircraftModelT<T>& aircraft() const noexcept { return aircraft_; }
  //! The airframe with its inner loops, when one flies.
  const CoupledAirframe* airframe() const noexcept { return airframe_ ? &airframe_->airframe() : nullptr; }
  //! The airframe in its air, when one flies.
  const AirframeFlight* airframe_flight() const noexcept { return airframe_ ? &*airframe_ : nullptr; }
  const Params& params() const noexcept { return params_; }

 private:
  static constexpr Gust kNoGust{};
  //! A wind from the right moves the air mass to the left.
  double gust_v_m_s() const noexcept { return -params_.crosswind_m_s; }

  Params params_;
  AircraftModelT<T> aircraft_;
  Turbulence turbulence_;
  RadarNoise radar_noise_;
  std::optional<AirframeFlight> airframe_;
  LateralPlant lateral_plant_;
  Xoshiro256ss lateral_noise_{1};  // the radar's lateral deviation's white noise
  std::uint64_t n_{0};
  double w_{0.0};
};

using SimulatedAircraft = SimulatedAircraftT<double>;

}  // namespace als
