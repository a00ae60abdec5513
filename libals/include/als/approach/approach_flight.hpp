#pragma once
// One approach flown offline from lock-on to touchdown or wave-off: the
// world (a dispersed aircraft, its turbulence and radar noise, the range
// closing at the ground speed, the deck), the ground (ApproachGuidance
// around the GroundController) and the aircraft's coupler, in the order a
// lockstep run over DDS takes:
//
//   1. x(n) = z(n) + noise(n), range(n)          the radar
//   2. r(n) = guidance(range(n), t_n, deck(t_n))  approach_guidance.hpp
//      δc(n) = GroundController(x(n), r(n))        model.md steps 2–5
//      phase(n) = monitor(e(n), że(n), the aircraft's report of n − 1)
//   3. the aircraft gets δc(n): couples if asked, flies it if coupled
//   4. z over [t_n, t_n + Δt] by RK4 with the flown command + w(n) held;
//      d(n + 1) = d(n) − V Δt,  V = airspeed − headwind
//   5. touchdown: z reaches the runway (0) or the deck; its time, point and
//      sink rate interpolated linearly inside the interval
//
// A template on the value type T (lanes.hpp): with BatchScalar, eight
// approaches, each with its own aircraft, seeds, offset, wind and deck
// phase, fly per loop step. The ground controller and the aircraft are
// batched; the guidance, coupler and disturbances are one scalar block per
// lane, so lane l is the double approach on lane l's run bit for bit.
//
// With an airframe (params.airframe; double only) step 4 flies the
// AirframeFlight instead of eq 1: the command is its pitch-attitude command,
// the Dryden gusts at its height replace w(n), the run's headwind is the
// reference of the air's mean-wind profile, and the range closes at the
// airframe's own ground speed of the interval (V0 + u) instead of V.
//
// With the lateral axis (params.lateral), each sample also runs the lateral
// loop beside the pitch one, the same way round: the radar's lateral
// deviation y(n) + its own white noise, the ground's lateral law
// (lateral_ground, the course y = 0 its reference), the bank command flown
// while the aircraft is coupled (wings level before) within its coupler's
// bank limit (capture, then tighter from the ten-second phase), and the lateral plant
// over the interval in the run's crosswind: eq 1's counterpart
// (lateral_plant.hpp, per lane) or the airframe's lateral axis in the
// Dryden v gust. The lock-on starts at the run's lateral offset and heading
// error, crabbed into the crosswind; the touchdown reports y and the crab.
// On a carrier the course is the angled deck's centreline, which the ship
// carries across the approach (approach_geometry.hpp): the radar's deviation
// and the touchdown's are against it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "als/approach/aircraft_coupler.hpp"
#include "als/approach/approach_aircraft.hpp"
#include "als/approach/approach_guidance.hpp"
#include "als/blocks/aircraft_model.hpp"
#include "als/blocks/disturbances.hpp"
#include "als/blocks/lateral_plant.hpp"
#include "als/blocks/random.hpp"
#include "als/loop/airframe_choice.hpp"
#include "als/loop/airframe_flight.hpp"
#include "als/loop/ground_controller.hpp"
#include "als/loop/simulated_aircraft.hpp"

namespace als {

//! What every approach of a campaign shares.
struct ApproachFlightParams {
  GroundControllerParams ground{};
  ApproachGuidanceParams guidance{};
  AircraftCouplerParams coupler{};
  Turbulence::Params turbulence{};
  RadarNoise::Params radar_noise{};
  bool turbulence_enabled{true};
  bool radar_noise_enabled{true};
  //! The paper's plant ("paper": eq 1 with each run's dispersed parameters),
  //! or an airframe in its air (airframe_choice.hpp); airspeed_m_s is then
  //! its trim airspeed.
  AirframeChoice airframe{};
  std::int64_t acquire_samples{5};    //!< used samples before the track is tracking (track.acquire_samples) [-]
  double airspeed_m_s{70.0};          //!< the approach speed [m/s]
  double start_to_aim_m{4200.0};      //!< lock-on: the distance to the aim point [m]
  double max_duration_s{300.0};       //!< an approach that has not ended by then is given up [s]
  //! Fly the lateral axis too (its law lateral_ground, its Δt ground's).
  bool lateral{false};
  GroundControllerParams lateral_ground{default_lateral_ground()};
  void validate() const;
};

//! One approach's draw: what a campaign disperses.
struct ApproachRun {
  std::uint64_t index{0};             //!< run number in the campaign [-]
  AircraftModelParams aircraft{};
  double initial_offset_m{0.0};       //!< from the intercept altitude at lock-on [m]
  double headwind_m_s{0.0};           //!< ground speed = airspeed − headwind [m/s]
  double crosswind_m_s{0.0};          //!< the wind across the course, + from the right [m/s] (flown with the lateral axis)
  //! An airframe's weight as a multiple of its data set's (approach speed ∝
  //! √weight, the same lift coefficient; airframe_choice.hpp) [-]
  double mass_scale{1.0};
  double cg_shift_mac{0.0};           //!< an airframe's c.g. aft of its data set's [fraction of c̄]
  double w20_m_s{-1.0};               //!< an airframe's Dryden W20 [m/s] (negative: the configured air's)
  bool shear{false};                  //!< an airframe flies the shear profile, its headwind the W200
  double radar_sigma_m{-1.0};         //!< σn of the radar noise's white part [m] (negative: the configured one)
  double deck_phase_rad{0.0};         //!< added to the deck's phase [rad]
  double lateral_offset_m{0.0};       //!< lock-on: right of the course [m] (the lateral axis)
  double heading_error_rad{0.0};      //!< lock-on: the heading right of the crab [rad] (the lateral axis)
  std::uint64_t seed{1};              //!< master seed of the turbulence and radar noise
};

//! The airframe and air run r's approach flies: the configured ones with r's
//! weight and c.g., its turbulence (W20) and shear if drawn, and r's headwind
//! as the mean wind's reference (W20, or W200 of a shear).
AirframeChoice airframe_of_run(const AirframeChoice& air, const ApproachRun& r);

//! The radar noise run r's approach is measured with: the configured one,
//! with r's white part if drawn.
inline RadarNoise::Params radar_noise_of_run(const RadarNoise::Params& noise, const ApproachRun& r) {
  RadarNoise::Params p = noise;
  if (r.radar_sigma_m >= 0.0) p.white_sigma_m = r.radar_sigma_m;
  return p;
}

//! The ground speed an approach starts at [m/s]: an airframe's own (V0 + u,
//! trimmed in its air), else the airspeed less the run's headwind.
inline double approach_ground_speed_m_s(const AirframeFlight* airframe, double airspeed_m_s, const ApproachRun& r) {
  return airframe ? airframe->ground_speed_m_s() : airspeed_m_s - r.headwind_m_s;
}

template <class T>
class ApproachFlightT {
 public:
  static constexpr std::size_t kLanes = lane_count_v<T>;

  //! One run per lane.
  ApproachFlightT(const ApproachFlightParams& params, std::span<const ApproachRun> runs)
      : params_((params.validate(), params)),
        dt_s_(params.ground.dt_s),
        ground_(same_lanes(params.ground)),
        lateral_ground_(same_lanes(lateral_law(params.lateral_ground, params.ground.dt_s))),
        aircraft_(aircraft_lanes(runs), params.ground.dt_s),
        lateral_plant_(params.airframe.lateral_plant, params.ground.dt_s) {
    first_lane<T>(runs, "ApproachFlight");
    const ApproachGeometry geometry(params.guidance.geometry);
    if (!params.airframe.paper()) {
      if constexpr (std::is_same_v<T, double>) {
        airframe_.emplace(airframe_of_run(params.airframe, runs[0]), dt_s_, derive_seed(runs[0].seed, kDrydenStream),
                          params.lateral);
      } else {
        throw std::invalid_argument("ApproachFlight: lanes fly the paper's plant only (aircraft.model \"paper\")");
      }
    }
    for (std::size_t l = 0; l < kLanes; ++l) {
      const auto& r = runs[l];
      const double ground_speed = approach_ground_speed_m_s(airframe(), params.airspeed_m_s, r);
      if (!(ground_speed > 1.0)) throw std::invalid_argument("ApproachFlight: the headwind leaves no ground speed");
      lanes_[l].guidance = ApproachGuidance(params.guidance);
      lanes_[l].aircraft = ApproachAircraft(geometry, params.coupler, params.start_to_aim_m, ground_speed,
                                            params.guidance.geometry.deck_heave_phase_rad + r.deck_phase_rad, r.index);
      lanes_[l].turbulence = Turbulence(params.turbulence, dt_s_, derive_seed(r.seed, kTurbulenceStream));
      lanes_[l].radar_noise = RadarNoise(radar_noise_of_run(params.radar_noise, r), dt_s_, derive_seed(r.seed, kRadarNoiseStream));
      lanes_[l].lateral_noise = Xoshiro256ss(derive_seed(r.seed, kLateralRadarNoiseStream));
      lanes_[l].lateral_sigma_m = radar_noise_of_run(params.radar_noise, r).white_sigma_m;
      set_lane(gust_v_, l, -r.crosswind_m_s);  // a wind from the right moves the air to the left
    }
    if (params.lateral) {
      T heading_error, offset;
      for (std::size_t l = 0; l < kLanes; ++l) {
        set_lane(heading_error, l, runs[l].heading_error_rad);
        set_lane(offset, l, runs[l].lateral_offset_m);
      }
      lateral_plant_.lock_on(offset, heading_error, gust_v_);
    }
    typename AircraftModelT<T>::State x0 = AircraftModelT<T>::State::Zero();
    T z0;
    for (std::size_t l = 0; l < kLanes; ++l)
      set_lane(z0, l, lanes_[0].guidance.lock_on_altitude_m(params.start_to_aim_m) + runs[l].initial_offset_m);
    x0[0] = z0;
    aircraft_.reset(x0);
    if constexpr (std::is_same_v<T, double>)
      if (airframe_) {
        airframe_->reset(z0, derive_seed(runs[0].seed, kDrydenStream));
        airframe_->reset_lateral(runs[0].lateral_offset_m, runs[0].heading_error_rad, runs[0].crosswind_m_s);
        lanes_[0].aircraft.set_ground_speed(airframe_->ground_speed_m_s());
      }
  }

  //! Flies every lane to its end; returns one outcome per lane.
  std::array<ApproachOutcome, kLanes> fly() {
    const auto max_samples = static_cast<std::uint64_t>(params_.max_duration_s / dt_s_);
    for (std::uint64_t n = 0; n < max_samples && !all_done(); ++n) step(n);
    std::array<ApproachOutcome, kLanes> out;
    for (std::size_t l = 0; l < kLanes; ++l) {
      out[l] = lanes_[l].aircraft.outcome();
      out[l].phase = lanes_[l].guidance.phase();
    }
    return out;
  }

  //! Runs sample n (in order, from 0).
  void step(std::uint64_t n) noexcept {
    const double t = static_cast<double>(n) * dt_s_;
    T measured, reference;
    const T z = altitude_m();
    // The radar noise's sine and the heave's angle are the same in every
    // lane; the noise's white part and the deck's phase are each lane's own.
    const double sine = params_.radar_noise_enabled ? lanes_[0].radar_noise.sine_m(n) : 0.0;
    const auto& geometry = lanes_[0].aircraft.geometry();
    const auto wt_ahead = geometry.deck_angle(t + params_.guidance.dmc_lead_s);
    const auto wt_next = geometry.deck_angle(static_cast<double>(n + 1) * dt_s_);
    for (std::size_t l = 0; l < kLanes; ++l) {                                        // 1
      auto& a = lanes_[l];
      const double noise = params_.radar_noise_enabled ? sine + a.radar_noise.white_m() : 0.0;
      set_lane(measured, l, lane(z, l) + noise);
      const DeckState ahead = a.aircraft.deck_at(wt_ahead);
      const auto g = a.guidance.reference(a.aircraft.range_m(), t, ahead.height_m, ahead.rate_m_s);  // 2
      set_lane(reference, l, g.reference_m);
    }
    if (n == 0) ground_.reset(measured);
    const auto c = ground_.step(measured, reference);
    T flown;
    for (std::size_t l = 0; l < kLanes; ++l) {
      auto& a = lanes_[l];
      if (!a.aircraft.outcome().touched_down) {
        ApproachObservation o = a.aircraft.report();
        // The track is tracking from its (acquire_samples + 1)-th used sample on (aircraft_track.hpp).
        o.tracking = static_cast<std::int64_t>(n) + 1 > params_.acquire_samples;
        o.error_m = lane(c.error_m, l);
        o.position_m = lane(c.position_m, l);
        o.error_rate_m_s = lane(c.ze_rate_m_s, l);
        // The lateral limit judges the previous sample's lateral track, as the tracker does.
        o.lateral_known = params_.lateral && n > 0;
        o.lateral_error_m = lane(previous_lateral_error_m_, l);
        a.guidance.monitor(o);
        const auto& st = a.guidance.state();
        a.aircraft.observe(params_.guidance, st.phase, st.waveoff_reason, st.last.time_to_go_s, o.error_m, n);
      }
      set_lane(flown, l, a.aircraft.command(t, lane(c.pitch_cmd_rad, l), a.guidance.phase()));   // 3
    }
    T bank{0.0};
    // The landing area's centreline (a carrier's angled deck moves it): the
    // radar measures against it, and the touchdown is judged against it.
    const double centre = geometry.centreline_m(t), centre_next = geometry.centreline_m(static_cast<double>(n + 1) * dt_s_);
    if (params_.lateral) {
      T measured_y;
      const T y = lateral_m();
      for (std::size_t l = 0; l < kLanes; ++l) {
        auto& a = lanes_[l];
        const double noise = params_.radar_noise_enabled ? a.lateral_sigma_m * a.lateral_noise.gaussian() : 0.0;
        set_lane(measured_y, l, (lane(y, l) + noise) - centre);
      }
      if (n == 0) lateral_ground_.reset(measured_y);
      const auto cl = lateral_ground_.step(measured_y, T(0.0));
      previous_lateral_error_m_ = cl.ze_m;
      // Flown while coupled, within the coupler's bank limit of the phase;
      // the wings held level before (and after a tilt).
      for (std::size_t l = 0; l < kLanes; ++l) set_lane(bank, l, lanes_[l].aircraft.bank(lane(cl.pitch_cmd_rad, l)));
    }
    T w{0.0};                                                                              // 4
    if constexpr (std::is_same_v<T, double>)
      if (airframe_) {
        const double z0 = airframe_->altitude_m(), climb0 = airframe_->climb_rate_m_s();
        lanes_[0].aircraft.set_ground_speed(airframe_->ground_speed_m_s());
        airframe_->begin_interval(params_.turbulence_enabled);
        const double y0 = airframe_->lateral_m(), psi0 = airframe_->heading_rad();
        airframe_->advance(flown, bank, dt_s_);
        if (params_.lateral)
          lanes_[0].aircraft.set_lateral_interval(y0 - centre, airframe_->lateral_m() - centre_next, psi0,
                                                  airframe_->heading_rad());
        close(0, n, z0, climb0, airframe_->altitude_m(), airframe_->climb_rate_m_s(), wt_next);
        return;
      }
    if (params_.turbulence_enabled) {
      std::array<Xoshiro256ss*, kLanes> rngs;
      double g[kLanes];
      for (std::size_t l = 0; l < kLanes; ++l) rngs[l] = &lanes_[l].turbulence.rng();
      gaussian_lanes(rngs, g);
      for (std::size_t l = 0; l < kLanes; ++l) set_lane(w, l, lanes_[l].turbulence.step_with(g[l]));
    }
    const auto before = aircraft_.state();
    aircraft_.advance(flown + w, dt_s_);
    const auto& after = aircraft_.state();
    if (params_.lateral) {
      const auto y0 = lateral_plant_.state();
      lateral_plant_.step(bank, gust_v_);
      const auto& y1 = lateral_plant_.state();
      using L = LateralPlantT<T>;
      for (std::size_t l = 0; l < kLanes; ++l)
        lanes_[l].aircraft.set_lateral_interval(lane(y0[L::kY], l) - centre, lane(y1[L::kY], l) - centre_next,
                                                lane(y0[L::kPsi], l), lane(y1[L::kPsi], l));
    }
    for (std::size_t l = 0; l < kLanes; ++l)                                               // 5
      close(l, n, lane(before[0], l), lane(before[1], l), lane(after[0], l), lane(after[1], l), wt_next);
  }

  const ApproachGuidance& guidance(std::size_t l) const noexcept { return lanes_[l].guidance; }
  const ApproachAircraft& approach_aircraft(std::size_t l) const noexcept { return lanes_[l].aircraft; }
  //! The paper's plant (unused with an airframe).
  const AircraftModelT<T>& aircraft() const noexcept { return aircraft_; }
  //! The airframe in its air, when one flies.
  const AirframeFlight* airframe() const noexcept { return airframe_ ? &*airframe_ : nullptr; }
  const GroundControllerT<T>& ground() const noexcept { return ground_; }
  const GroundControllerT<T>& lateral_ground() const noexcept { return lateral_ground_; }
  //! y [m] right of the course (0 without the lateral axis).
  T lateral_m() const noexcept {
    if constexpr (std::is_same_v<T, double>)
      if (airframe_) return airframe_->lateral_m();
    return lateral_plant_.lateral_m();
  }

 private:
  struct Lane {
    ApproachGuidance guidance{};
    ApproachAircraft aircraft{};
    Turbulence turbulence{};
    RadarNoise radar_noise{};
    Xoshiro256ss lateral_noise{1};  // the radar's lateral deviation's white noise
    double lateral_sigma_m{0.0};
  };

  T altitude_m() const noexcept {
    if constexpr (std::is_same_v<T, double>)
      if (airframe_) return airframe_->altitude_m();
    return aircraft_.altitude_m();
  }
  //! Step 5 for lane l: the interval's ends; a touchdown tells the monitor.
  void close(std::size_t l, std::uint64_t n, double z0, double climb0, double z1, double climb1,
             const ApproachGeometry::Angle& wt_next) noexcept {
    auto& a = lanes_[l];
    if (a.aircraft.close_interval(n, dt_s_, z0, climb0, z1, climb1, wt_next)) {
      ApproachObservation o;
      o.on_ground = true;
      a.guidance.monitor(o);
    }
  }

  bool all_done() const noexcept {
    return std::all_of(lanes_.begin(), lanes_.end(), [](const Lane& a) { return a.aircraft.done(); });
  }
  static std::array<GroundControllerParams, kLanes> same_lanes(const GroundControllerParams& p) {
    std::array<GroundControllerParams, kLanes> a;
    a.fill(p);
    return a;
  }
  static std::array<AircraftModelParams, kLanes> aircraft_lanes(std::span<const ApproachRun> runs) {
    first_lane<T>(runs, "ApproachFlight");
    std::array<AircraftModelParams, kLanes> a;
    for (std::size_t l = 0; l < kLanes; ++l) a[l] = runs[l].aircraft;
    return a;
  }

  ApproachFlightParams params_;
  double dt_s_;
  GroundControllerT<T> ground_;
  GroundControllerT<T> lateral_ground_;
  AircraftModelT<T> aircraft_;
  LateralPlantT<T> lateral_plant_;
  T gust_v_{0.0};  // each lane's mean crosswind as the air mass's velocity to the right
  T previous_lateral_error_m_{0.0};  // the lateral law's filtered error of the last sample
  std::optional<AirframeFlight> airframe_;
  std::array<Lane, kLanes> lanes_{};
};

using ApproachFlight = ApproachFlightT<double>;

//! One approach, flown alone.
ApproachOutcome fly_approach(const ApproachFlightParams& params, const ApproachRun& run);

}  // namespace als
