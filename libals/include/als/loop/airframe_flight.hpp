#pragma once
// An airframe with its inner loops (coupled_airframe.hpp) flown through the
// air (atmosphere/): the Dryden gusts met at its height and airspeed, the
// mean wind at its height. SimulatedAircraft (the loop, als-sim) and
// ApproachFlight (the campaign) fly it the same way:
//
//   reset(h0):         trimmed in the air mass, u = −headwind(h0)
//   begin_interval():  g(n) = Dryden(height(n), V_air(n))   held over the interval
//   advance(θc, h):    x over h by RK4 with
//                        u_g = g_u(n) − headwind(height),  w_g = g_w(n)
//
//   height = max(0, height_offset_m + h)   the air's laws' height above ground
//   V_air  = V0 + u − u_g                  the airspeed the gusts are met at
//   V_gnd  = V0 + u                        along the course, over the ground
//
// With the lateral axis (lateral = true), the airframe's lateral-directional
// axis (coupled_lateral_airframe.hpp) flies the bank command beside it, in
// the Dryden v gust and the run's crosswind (+ from the right):
//
//   vg = g_v(n) − crosswind        the air mass's velocity to the right
//   reset: crabbed into the mean crosswind, wings level (v = vg, ψ = −vg/U
//          + the heading error), y at the lateral offset
//
// The step allocates, throws and logs nothing.

#include <cstdint>
#include <optional>

#include "als/airframe/coupled_airframe.hpp"
#include "als/airframe/coupled_lateral_airframe.hpp"
#include "als/atmosphere/dryden_turbulence.hpp"
#include "als/atmosphere/wind_profile.hpp"
#include "als/loop/airframe_choice.hpp"

namespace als {

class AirframeFlight {
 public:
  //! Validates the choice (not the paper's plant) and dt_s; throws
  //! std::invalid_argument or ParameterError naming the field.
  AirframeFlight(const AirframeChoice& choice, double dt_s, std::uint64_t dryden_seed, bool lateral = false);

  //! At altitude_m [m], trimmed in the air mass; the gusts' stream restarts
  //! from dryden_seed in its stationary state.
  void reset(double altitude_m, std::uint64_t dryden_seed) noexcept;
  //! Draws the gusts of the interval (turbulence off: none).
  void begin_interval(bool turbulence) noexcept;
  //! Flies the pitch-attitude command [rad] for h_s [s] with the interval's gusts.
  void advance(double pitch_cmd_rad, double h_s) noexcept;
  //! ... and the bank command [rad] (the lateral axis).
  void advance(double pitch_cmd_rad, double bank_cmd_rad, double h_s) noexcept;
  //! The lateral axis at lock-on: y [m] right of the course, the heading
  //! [rad] right of the crab the mean crosswind [m/s, + from the right] asks.
  void reset_lateral(double lateral_m, double heading_error_rad, double crosswind_m_s) noexcept;
  bool lateral() const noexcept { return lateral_.has_value(); }
  //! y [m], ψ [rad] (0 without the lateral axis).
  double lateral_m() const noexcept { return lateral_ ? lateral_->lateral_m() : 0.0; }
  double heading_rad() const noexcept { return lateral_ ? lateral_->heading_rad() : 0.0; }
  const CoupledLateralAirframe* lateral_airframe() const noexcept { return lateral_ ? &*lateral_ : nullptr; }
  //! At rest at altitude_m (every perturbation zero): on the ground.
  void rest_at(double altitude_m) noexcept;

  double altitude_m() const noexcept { return airframe_.altitude_m(); }
  double climb_rate_m_s() const noexcept { return airframe_.climb_rate_m_s(); }
  double vertical_acc_m_s2() const noexcept { return airframe_.vertical_acc_m_s2(); }
  //! V_air [m/s]: the trim airspeed and the perturbation against the air
  //! met now (the interval's gust, the mean wind at the height now).
  double airspeed_m_s() const noexcept;
  //! V_gnd [m/s]: along the course, over the ground.
  double ground_speed_m_s() const noexcept { return trim_airspeed_m_s_ + airframe_.state()[CoupledAirframe::kU]; }
  //! The mean wind from ahead at the aircraft's height now [m/s].
  double headwind_m_s() const noexcept { return wind_.headwind_m_s(height_m()); }
  const Gust& gust() const noexcept { return gust_; }
  const CoupledAirframe& airframe() const noexcept { return airframe_; }

 private:
  double height_m() const noexcept;

  double height_offset_m_;
  double trim_airspeed_m_s_;
  CoupledAirframe airframe_;
  std::optional<CoupledLateralAirframe> lateral_;
  double crosswind_m_s_{0.0};
  DrydenTurbulence dryden_;
  WindProfile wind_;
  Gust gust_{};
};

}  // namespace als
