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

#include <cstdint>

#include "als/blocks/aircraft_model.hpp"
#include "als/blocks/disturbances.hpp"
#include "als/loop/reference.hpp"

namespace als {

//! Seeds of the independent random streams, derived from one master seed.
inline constexpr std::uint64_t kTurbulenceStream = 1;
inline constexpr std::uint64_t kRadarNoiseStream = 2;

struct SimulatedAircraftParams {
  double dt_s{0.05};                  //!< Δt [s]
  AircraftModelParams aircraft{};
  Turbulence::Params turbulence{};
  RadarNoise::Params radar_noise{};
  bool turbulence_enabled{false};
  bool radar_noise_enabled{false};
  Reference reference{};              //!< r(t), the plan the ground flies
  double initial_altitude_m{0.0};     //!< z(0) [m]
  std::uint64_t seed{1};              //!< master seed of the disturbance streams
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
        radar_noise_(params.radar_noise, params.dt_s, derive_seed(params.seed, kRadarNoiseStream)) {
    reset();
  }

  void reset() noexcept {
    typename AircraftModelT<T>::State x0 = AircraftModelT<T>::State::Zero();
    x0[0] = params_.initial_altitude_m;
    aircraft_.reset(x0);
    turbulence_.reset(derive_seed(params_.seed, kTurbulenceStream));
    radar_noise_.reset(derive_seed(params_.seed, kRadarNoiseStream));
    n_ = 0;
  }

  //! Sample n's measurement (step 1). Call once per sample, then fly().
  Measurement measure() noexcept {
    Measurement m;
    m.n = n_;
    m.t_s = static_cast<double>(n_) * params_.dt_s;
    m.reference_m = params_.reference.at(m.t_s);
    m.altitude_m = aircraft_.altitude_m();
    m.noise_m = params_.radar_noise_enabled ? radar_noise_.step() : 0.0;
    m.measured_m = m.altitude_m + m.noise_m;
    return m;
  }

  //! Flies δc(n) [rad] over one sample (step 6); returns the turbulence w(n) [rad].
  double fly(const T& pitch_cmd_rad) noexcept {
    const double w = begin_interval();
    advance(pitch_cmd_rad, params_.dt_s);
    end_interval();
    return w;
  }

  //! Starts the interval after measure(): draws and returns w(n) [rad].
  double begin_interval() noexcept {
    w_ = params_.turbulence_enabled ? turbulence_.step() : 0.0;
    return w_;
  }
  //! Flies δc [rad] (+ w(n)) for h_s [s] of the current interval.
  void advance(const T& pitch_cmd_rad, double h_s) noexcept { aircraft_.advance(pitch_cmd_rad + w_, h_s); }
  //! Closes sample n; the next measure() is sample n + 1.
  void end_interval() noexcept { ++n_; }
  //! Puts the aircraft at rest at altitude_m [m] (every rate zero): an
  //! aircraft on the ground, which the command no longer moves.
  void rest_at(double altitude_m) noexcept {
    typename AircraftModelT<T>::State x = AircraftModelT<T>::State::Zero();
    x[0] = altitude_m;
    aircraft_.reset(x);
  }

  std::uint64_t sample_index() const noexcept { return n_; }
  //! w(n) of the current (or last) interval [rad].
  double turbulence() const noexcept { return w_; }
  const AircraftModelT<T>& aircraft() const noexcept { return aircraft_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  AircraftModelT<T> aircraft_;
  Turbulence turbulence_;
  RadarNoise radar_noise_;
  std::uint64_t n_{0};
  double w_{0.0};
};

using SimulatedAircraft = SimulatedAircraftT<double>;

}  // namespace als
