#include "als/approach/aircraft_coupler.hpp"

#include <algorithm>

#include "als/blocks/parameter_error.hpp"

namespace als {

std::string_view to_string(UncoupleReason r) noexcept {
  switch (r) {
    case UncoupleReason::kNone: return "none";
    case UncoupleReason::kNotReady: return "not-ready";
    case UncoupleReason::kTilt: return "tilt";
    case UncoupleReason::kTouchdown: return "touchdown";
  }
  return "?";
}

void AircraftCouplerParams::validate() const {
  require_open_closed("tilt_after_s", tilt_after_s, 0.0, 60.0);
  require_open_closed("bank_limit_rad", bank_limit_rad, 0.0, 1.5);
  require_open_closed("final_bank_limit_rad", final_bank_limit_rad, 0.0, bank_limit_rad);
}

double AircraftCoupler::bank(double bank_cmd_rad, bool final_phase) const noexcept {
  if (!state_.coupled) return 0.0;
  const double limit = final_phase ? params_.final_bank_limit_rad : params_.bank_limit_rad;
  return std::clamp(bank_cmd_rad, -limit, limit);
}

void AircraftCoupler::tick(double t_s) noexcept {
  auto& s = state_;
  if (s.coupled && t_s - s.last_command_s >= params_.tilt_after_s) {
    s.coupled = false;
    s.reason = UncoupleReason::kTilt;
    ++s.tilts;
  }
}

double AircraftCoupler::command(double t_s, double pitch_cmd_rad, bool couple_requested) noexcept {
  auto& s = state_;
  if (s.reason == UncoupleReason::kTouchdown) return s.flown_pitch_rad;
  tick(t_s);
  ++s.commands;
  s.any_command = true;
  s.last_command_s = t_s;
  if (!s.coupled && couple_requested) {
    s.coupled = true;
    s.reason = UncoupleReason::kNone;
    s.coupled_at_command = s.commands;
    ++s.couples;
  }
  if (s.coupled) {
    s.flown_pitch_rad = pitch_cmd_rad;
    ++s.commands_flown;
  }
  return s.flown_pitch_rad;
}

void AircraftCoupler::touchdown() noexcept {
  state_.coupled = false;
  state_.reason = UncoupleReason::kTouchdown;
}

}  // namespace als
