#include "als/approach/approach_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "als/blocks/parameter_error.hpp"

namespace als {

std::string_view to_string(ApproachPhase p) noexcept {
  switch (p) {
    case ApproachPhase::kAcquired: return "acquired";
    case ApproachPhase::kReady: return "ready";
    case ApproachPhase::kCoupled: return "coupled";
    case ApproachPhase::kCommandControl: return "command-control";
    case ApproachPhase::kTenSecond: return "ten-second";
    case ApproachPhase::kWaveOff: return "wave-off";
    case ApproachPhase::kTouchdown: return "touchdown";
  }
  return "?";
}

std::string_view to_string(WaveOffReason r) noexcept {
  switch (r) {
    case WaveOffReason::kNone: return "none";
    case WaveOffReason::kAltitudeHigh: return "altitude-high";
    case WaveOffReason::kAltitudeLow: return "altitude-low";
    case WaveOffReason::kSinkRate: return "sink-rate";
    case WaveOffReason::kUncoupled: return "uncoupled";
    case WaveOffReason::kTrackLost: return "track-lost";
    case WaveOffReason::kLateral: return "lateral";
  }
  return "?";
}

void ApproachGuidanceParams::validate() const {
  geometry.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  require_closed("intercept_altitude_m", intercept_altitude_m, 0.0, 1e4);
  require_open_closed("nominal_ground_speed_m_s", nominal_ground_speed_m_s, 0.0, 500.0);
  require_open_closed("range_alpha", range_alpha, 0.0, 1.0);
  require_open_closed("range_beta", range_beta, 0.0, 1.0);
  require_closed("dmc_start_s", dmc_start_s, 0.0, 600.0);
  require_open_closed("dmc_fade_s", dmc_fade_s, 0.0, 60.0);
  require_closed("dmc_gain", dmc_gain, 0.0, 2.0);
  require_closed("dmc_lead_s", dmc_lead_s, 0.0, 30.0);
  require_closed("window_end_s", window_end_s, 0.0, 600.0);
  require_closed("window_start_s", window_start_s, window_end_s, 600.0);
  require_open_closed("max_altitude_error_m", max_altitude_error_m, 0.0, 1e3);
  require_open_closed("max_sink_rate_m_s", max_sink_rate_m_s, 0.0, 100.0);
  require_closed("max_lateral_error_m", max_lateral_error_m, 0.0, 1e4);
  require_open_closed("waveoff_climb_rate_m_s", waveoff_climb_rate_m_s, 0.0, 50.0);
}

ApproachGuidance::ApproachGuidance(const Params& params)
    : params_((params.validate(), params)), geometry_(params.geometry) {}

GuidanceReference ApproachGuidance::reference(double range_m, double t_s, double deck_m,
                                              double deck_rate_m_s) noexcept {
  auto& s = state_;
  const double dt = params_.dt_s;
  const double d = geometry_.to_aim_m(range_m);
  if (s.n == 0) {
    s.to_aim_m = d;
    s.ground_speed_m_s = params_.nominal_ground_speed_m_s;
  } else {
    const double predicted = s.to_aim_m - s.ground_speed_m_s * dt;   // d_p = d̂ − V̂ Δt
    const double innovation = d - predicted;                         // ν
    s.to_aim_m = predicted + params_.range_alpha * innovation;       // d̂ = d_p + α ν
    s.ground_speed_m_s -= params_.range_beta / dt * innovation;      // V̂ = V̂ − (β/Δt) ν
  }
  ++s.n;
  return law(t_s, deck_m, deck_rate_m_s);
}

GuidanceReference ApproachGuidance::coast_reference(double t_s, double deck_m, double deck_rate_m_s) noexcept {
  auto& s = state_;
  if (s.n == 0) return law(t_s, deck_m, deck_rate_m_s);
  s.to_aim_m -= s.ground_speed_m_s * params_.dt_s;  // d̂ = d̂ − V̂ Δt
  ++s.n;
  return law(t_s, deck_m, deck_rate_m_s);
}

GuidanceReference ApproachGuidance::law(double t_s, double deck_m, double deck_rate_m_s) noexcept {
  auto& s = state_;
  s.t_s = t_s;
  GuidanceReference g;
  g.to_aim_m = s.to_aim_m;
  g.ground_speed_m_s = s.ground_speed_m_s;
  g.time_to_go_s = s.ground_speed_m_s > 1.0 ? s.to_aim_m / s.ground_speed_m_s
                                            : std::numeric_limits<double>::infinity();
  if (s.phase == ApproachPhase::kWaveOff) {
    //   r = p_wo + v_climb (t − t_wo)
    g.reference_rate_m_s = params_.waveoff_climb_rate_m_s;
    g.reference_m = s.waveoff_position_m + params_.waveoff_climb_rate_m_s * (t_s - s.waveoff_s);
    s.last = g;
    return g;
  }

  const double tan_gamma = geometry_.tan_glide_slope();
  const double glide_m = geometry_.glide_slope_m(s.to_aim_m);
  if (!s.flaring) {
    const double h_f = geometry_.flare_height_m(s.ground_speed_m_s);
    const double tau = geometry_.flare_tau_s(h_f, s.ground_speed_m_s);
    if (h_f > 0.0 && glide_m <= h_f && tau > 0.0 && !level(glide_m)) {
      s.flaring = true;
      s.flare_height_m = h_f;
      s.flare_tau_s = tau;
      s.flare_offset_m = geometry_.flare_offset_m(tau);                        // h0 = v_td τ
      s.flare_start_s = t_s - (h_f - glide_m) / (s.ground_speed_m_s * tan_gamma);  // the crossing
    }
  }
  if (s.flaring) {
    //   h(t) = (h_f + h0) e^(−(t − t_f)/τ) − h0,   ḣ = −(h + h0)/τ
    g.reference_m =
        (s.flare_height_m + s.flare_offset_m) * std::exp(-(t_s - s.flare_start_s) / s.flare_tau_s) - s.flare_offset_m;
    g.reference_rate_m_s = -(g.reference_m + s.flare_offset_m) / s.flare_tau_s;
  } else if (level(glide_m)) {
    g.reference_m = params_.intercept_altitude_m;
    g.reference_rate_m_s = 0.0;
  } else {
    g.reference_m = glide_m;
    g.reference_rate_m_s = -s.ground_speed_m_s * tan_gamma;
  }
  if (geometry_.params().profile == ApproachProfile::kCarrier && g.time_to_go_s <= params_.dmc_start_s) {
    //   + w z_deck, w from 0 to 1 over dmc_fade_s
    const double w = params_.dmc_gain * std::min(1.0, (params_.dmc_start_s - g.time_to_go_s) / params_.dmc_fade_s);
    g.deck_compensation_m = w * deck_m;
    g.reference_m += g.deck_compensation_m;
    g.reference_rate_m_s += w * deck_rate_m_s;
  }
  s.last = g;
  return g;
}

bool ApproachGuidance::level(double glide_m) const noexcept {
  return params_.intercept_altitude_m > 0.0 && glide_m >= params_.intercept_altitude_m;
}

double ApproachGuidance::lock_on_altitude_m(double to_aim_m) const noexcept {
  const double glide_m = geometry_.glide_slope_m(to_aim_m);
  return level(glide_m) ? params_.intercept_altitude_m : glide_m;
}

void ApproachGuidance::enter(ApproachPhase p) noexcept {
  state_.phase = p;
  state_.phase_since_s = state_.t_s;
  ++state_.transitions;
}

void ApproachGuidance::wave_off(WaveOffReason reason, double position_m) noexcept {
  if (finished()) return;
  state_.waveoff_reason = reason;
  state_.waveoff_s = state_.t_s;
  state_.waveoff_time_to_go_s = state_.last.time_to_go_s;
  state_.waveoff_position_m = position_m;
  enter(ApproachPhase::kWaveOff);
}

bool ApproachGuidance::monitor(const ApproachObservation& o) noexcept {
  if (finished()) return false;
  const auto before = state_.phase;
  const double t_go = state_.last.time_to_go_s;
  if (o.on_ground) {
    enter(ApproachPhase::kTouchdown);
    return true;
  }
  const bool in_window = t_go <= params_.window_start_s && t_go > params_.window_end_s;
  const bool engaged = before == ApproachPhase::kCoupled || before == ApproachPhase::kCommandControl ||
                       before == ApproachPhase::kTenSecond;
  if (engaged && !o.coupled) {
    ++state_.uncouples;
    if (in_window) {
      wave_off(WaveOffReason::kUncoupled, o.position_m);
    } else {
      enter(ApproachPhase::kReady);
    }
    return true;
  }
  if (in_window) {
    //   sink = −ż,  ż = ṙ − że
    const double sink_m_s = -(state_.last.reference_rate_m_s - o.error_rate_m_s);
    WaveOffReason why = WaveOffReason::kNone;
    if (o.error_m > params_.max_altitude_error_m) why = WaveOffReason::kAltitudeLow;
    else if (o.error_m < -params_.max_altitude_error_m) why = WaveOffReason::kAltitudeHigh;
    else if (sink_m_s > params_.max_sink_rate_m_s) why = WaveOffReason::kSinkRate;
    else if (o.lateral_known && params_.max_lateral_error_m > 0.0 &&
             std::abs(o.lateral_error_m) > params_.max_lateral_error_m)
      why = WaveOffReason::kLateral;
    if (why != WaveOffReason::kNone) {
      wave_off(why, o.position_m);
      return true;
    }
  }
  switch (before) {
    case ApproachPhase::kAcquired:
      if (o.tracking) enter(ApproachPhase::kReady);
      break;
    case ApproachPhase::kReady:
      if (o.coupled) enter(ApproachPhase::kCoupled);
      break;
    case ApproachPhase::kCoupled:
      if (o.flying_commands) enter(ApproachPhase::kCommandControl);
      break;
    case ApproachPhase::kCommandControl:
      if (t_go <= params_.dmc_start_s) enter(ApproachPhase::kTenSecond);
      break;
    default: break;
  }
  return state_.phase != before;
}

}  // namespace als
