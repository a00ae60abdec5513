#pragma once
// The aircraft's side of one simulated approach, beside its altitude
// dynamics (AircraftModel, flown by the caller): the range closing at the
// ground speed, the deck under it, its coupler, and the touchdown.
//
//   d(n + 1) = d(n) − V Δt,  V = airspeed − headwind      along the course
//   touchdown in [t_n, t_n+1]: z − z_deck crosses 0;
//     f = a0 / (a0 − a1)  (a = z − z_deck at either end)
//     t_td = t_n + f Δt,  point = aim − (d(n) − f V Δt),
//     sink = −(ż0 + f (ż1 − ż0)),  ż relative to the deck
//
// The offline campaign (approach_flight.hpp) and als-sim fly the same block,
// so an approach over DDS in lockstep ends where the offline one does.

#include <cstdint>
#include <string>

#include "als/approach/aircraft_coupler.hpp"
#include "als/approach/approach_guidance.hpp"

namespace als {

//! How one approach ended (or has not yet).
struct ApproachOutcome {
  std::uint64_t index{0};
  bool touched_down{false};
  bool waved_off{false};
  WaveOffReason waveoff_reason{WaveOffReason::kNone};
  double waveoff_time_to_go_s{0.0};   //!< [s]
  double touchdown_time_s{0.0};       //!< from lock-on [s]
  double touchdown_point_m{0.0};      //!< past the threshold (runway) or the ramp (carrier) [m]
  double sink_rate_m_s{0.0};          //!< at touchdown, relative to the runway or deck [m/s]
  std::uint32_t wire{0};              //!< carrier: the wire caught (0: a bolter, a ramp strike, or a runway)
  //! touched down before the threshold (runway: a short landing) or the ramp
  //! (carrier: a ramp strike, no wire)
  bool undershoot{false};
  double max_abs_error_window_m{0.0}; //!< largest |e| in the wave-off window [m]
  //! The lateral axis (when flown): right of the centreline at touchdown,
  //! and the heading off it (the crab left at touchdown) [m], [rad].
  double touchdown_lateral_m{0.0};
  double touchdown_crab_rad{0.0};
  std::uint64_t samples{0};           //!< radar samples flown [-]
  ApproachPhase phase{ApproachPhase::kAcquired};
  bool operator==(const ApproachOutcome&) const = default;
};

//! How a touchdown ended, in words: "ramp strike" or "short landing (before
//! the threshold)" for an undershoot, else "wire N" or "bolter" (carrier),
//! "on the runway"; "" when it did not touch down.
std::string landing_of(const ApproachOutcome& o, ApproachProfile profile);

//! The heave under the aircraft at one instant.
struct DeckState {
  double height_m{0.0};   //!< z_deck [m]
  double rate_m_s{0.0};   //!< ż_deck [m/s]
};

class ApproachAircraft {
 public:
  ApproachAircraft() = default;
  //! ground_speed_m_s > 0; deck_phase_rad: the heave's phase (the config's
  //! plus this approach's draw).
  ApproachAircraft(const ApproachGeometry& geometry, const AircraftCoupler::Params& coupler, double start_to_aim_m,
                   double ground_speed_m_s, double deck_phase_rad, std::uint64_t index);

  //! The radar's range of the aircraft now [m].
  double range_m() const noexcept { return geometry_.range_m(to_aim_m_); }
  double to_aim_m() const noexcept { return to_aim_m_; }
  double ground_speed_m_s() const noexcept { return ground_speed_m_s_; }
  //! The next interval's ground speed [m/s] (an airframe's changes as it
  //! flies; eq 1's stays the one it started with).
  void set_ground_speed(double ground_speed_m_s) noexcept { ground_speed_m_s_ = ground_speed_m_s; }
  double deck_phase_rad() const noexcept { return deck_phase_rad_; }
  //! The deck at t [s] (the ship's prediction: t + lead).
  DeckState deck_at(double t_s) const noexcept { return deck_at(geometry_.deck_angle(t_s)); }
  //! The deck at the heave's angle ωt (geometry().deck_angle(t)), shared by many aircraft.
  DeckState deck_at(const ApproachGeometry::Angle& wt) const noexcept {
    return {geometry_.deck_m(wt, phase_), geometry_.deck_rate_m_s(wt, phase_)};
  }
  const ApproachGeometry& geometry() const noexcept { return geometry_; }

  //! A command arrived at t [s] with the ground's phase; returns what the aircraft flies [rad].
  double command(double t_s, double pitch_cmd_rad, ApproachPhase phase) noexcept {
    final_ = phase == ApproachPhase::kTenSecond || phase == ApproachPhase::kTouchdown;
    return coupler_.command(t_s, pitch_cmd_rad, phase != ApproachPhase::kAcquired);
  }
  //! Time passes to t [s] without a command (the tilt check).
  void tick(double t_s) noexcept { coupler_.tick(t_s); }
  //! The bank it flies of the ground's bank command [rad] (the coupler's
  //! limits; final from the phase of the last command on: ten-second or
  //! later).
  double bank(double bank_cmd_rad) const noexcept { return coupler_.bank(bank_cmd_rad, final_); }

  //! What the ground's monitor learns from the aircraft's last report.
  ApproachObservation report() const noexcept;
  //! What the ground made of sample n (its command's phase, wave-off
  //! reason, time to go and error): the window's largest |e|, a wave-off.
  void observe(const ApproachGuidanceParams& p, ApproachPhase phase, WaveOffReason reason, double time_to_go_s,
               double error_m, std::uint64_t n) noexcept;

  //! Closes the interval [t_n, t_n+1] of sample n with the aircraft's
  //! altitude and climb rate at either end; returns true on touchdown.
  bool close_interval(std::uint64_t n, double dt_s, double z0_m, double climb0_m_s, double z1_m,
                      double climb1_m_s) noexcept {
    return close_interval(n, dt_s, z0_m, climb0_m_s, z1_m, climb1_m_s,
                          geometry_.deck_angle(static_cast<double>(n + 1) * dt_s));
  }
  //! ... with the heave's angle at t_n+1 given.
  bool close_interval(std::uint64_t n, double dt_s, double z0_m, double climb0_m_s, double z1_m, double climb1_m_s,
                      const ApproachGeometry::Angle& wt_next) noexcept;

  //! The lateral axis over the interval in flight: y [m] and ψ [rad] at
  //! either end, interpolated at a touchdown inside it (close_interval).
  void set_lateral_interval(double y0_m, double y1_m, double psi0_rad, double psi1_rad) noexcept {
    lateral_ = {y0_m, y1_m, psi0_rad, psi1_rad};
  }

  bool done() const noexcept { return outcome_.touched_down || outcome_.waved_off; }
  const ApproachOutcome& outcome() const noexcept { return outcome_; }
  const AircraftCoupler& coupler() const noexcept { return coupler_; }

 private:
  ApproachGeometry geometry_{};
  AircraftCoupler coupler_{};
  bool final_{false};      //!< the last command's phase was ten-second or later
  double to_aim_m_{0.0};
  double ground_speed_m_s_{1.0};
  double deck_phase_rad_{0.0};
  ApproachGeometry::Angle phase_{};
  struct LateralInterval {
    double y0, y1, psi0, psi1;
  };
  LateralInterval lateral_{0.0, 0.0, 0.0, 0.0};
  DeckState deck_{};       //!< at t_n of the sample in flight
  bool deck_known_{false};
  ApproachOutcome outcome_{};
};

}  // namespace als
