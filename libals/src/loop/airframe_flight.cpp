#include "als/loop/airframe_flight.hpp"

#include <algorithm>
#include <stdexcept>

namespace als {
namespace {

CoupledAirframeParams checked(const AirframeChoice& choice) {
  if (choice.paper()) throw std::invalid_argument("AirframeFlight: aircraft.model \"paper\" has no airframe");
  choice.validate();
  return choice.coupled();
}

DrydenTurbulence::Params dryden_of(const AirframeChoice& choice, bool lateral) {
  auto p = choice.dryden();
  p.lateral = lateral;  // vg is drawn only for an aircraft that flies it
  return p;
}

}  // namespace

AirframeFlight::AirframeFlight(const AirframeChoice& choice, double dt_s, std::uint64_t dryden_seed, bool lateral)
    : height_offset_m_(choice.height_offset_m),
      trim_airspeed_m_s_(0.0),
      airframe_(checked(choice), dt_s),
      dryden_(dryden_of(choice, lateral), dt_s, dryden_seed),
      wind_(choice.wind_profile()) {
  if (lateral) lateral_.emplace(choice.coupled_lateral(), dt_s);
  trim_airspeed_m_s_ = airframe_.params().airframe.flight.airspeed_m_s;
  reset(0.0, dryden_seed);
}

void AirframeFlight::reset_lateral(double lateral_m, double heading_error_rad, double crosswind_m_s) noexcept {
  crosswind_m_s_ = crosswind_m_s;
  if (!lateral_) return;
  const double vg = -crosswind_m_s;
  CoupledLateralAirframe::State x = CoupledLateralAirframe::State::Zero();
  x[CoupledLateralAirframe::kV] = vg;
  x[CoupledLateralAirframe::kPsi] = -vg / lateral_->params().airframe.flight.airspeed_m_s + heading_error_rad;
  x[CoupledLateralAirframe::kY] = lateral_m;
  lateral_->reset(x);
}

void AirframeFlight::advance(double pitch_cmd_rad, double bank_cmd_rad, double h_s) noexcept {
  advance(pitch_cmd_rad, h_s);
  if (lateral_) lateral_->advance({bank_cmd_rad, gust_.v_m_s - crosswind_m_s_}, h_s);
}

double AirframeFlight::height_m() const noexcept { return std::max(0.0, height_offset_m_ + airframe_.altitude_m()); }

double AirframeFlight::airspeed_m_s() const noexcept {
  return trim_airspeed_m_s_ + airframe_.state()[CoupledAirframe::kU] - (gust_.u_m_s - headwind_m_s());
}

void AirframeFlight::reset(double altitude_m, std::uint64_t dryden_seed) noexcept {
  // Trimmed in the air mass: the mean wind's headwind off the ground speed
  // (the headwind at the height the altitude puts it at).
  CoupledAirframe::State x = CoupledAirframe::State::Zero();
  x[CoupledAirframe::kH] = altitude_m;
  airframe_.reset(x);
  x[CoupledAirframe::kU] = -wind_.headwind_m_s(height_m());
  airframe_.reset(x);
  gust_ = {};
  dryden_.reset(dryden_seed);
  dryden_.start_stationary(height_m(), airspeed_m_s());
}

void AirframeFlight::begin_interval(bool turbulence) noexcept {
  if (turbulence) gust_ = dryden_.step(height_m(), airspeed_m_s());
}

void AirframeFlight::advance(double pitch_cmd_rad, double h_s) noexcept {
  // The air mass along the flight path: a headwind is −x.
  const double headwind = wind_.headwind_m_s(height_m());
  airframe_.advance({pitch_cmd_rad, gust_.u_m_s - headwind, gust_.w_m_s}, h_s);
}

void AirframeFlight::rest_at(double altitude_m) noexcept {
  CoupledAirframe::State x = CoupledAirframe::State::Zero();
  x[CoupledAirframe::kH] = altitude_m;
  airframe_.reset(x);
}

}  // namespace als
