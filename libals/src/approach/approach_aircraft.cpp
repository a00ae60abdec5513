#include "als/approach/approach_aircraft.hpp"

#include <algorithm>
#include <cmath>

namespace als {

std::string landing_of(const ApproachOutcome& o, ApproachProfile profile) {
  if (!o.touched_down) return "";
  const bool carrier = profile == ApproachProfile::kCarrier;
  if (o.undershoot) return carrier ? "ramp strike" : "short landing (before the threshold)";
  if (!carrier) return "on the runway";
  return o.wire > 0 ? "wire " + std::to_string(o.wire) : "bolter";
}

ApproachAircraft::ApproachAircraft(const ApproachGeometry& geometry, const AircraftCoupler::Params& coupler,
                                   double start_to_aim_m, double ground_speed_m_s, double deck_phase_rad,
                                   std::uint64_t index)
    : geometry_(geometry),
      coupler_(coupler),
      to_aim_m_(start_to_aim_m),
      ground_speed_m_s_(ground_speed_m_s),
      deck_phase_rad_(deck_phase_rad),
      phase_(ApproachGeometry::phase_angle(deck_phase_rad)) {
  outcome_.index = index;
}

ApproachObservation ApproachAircraft::report() const noexcept {
  ApproachObservation o;
  o.coupled = coupler_.coupled();
  o.flying_commands = coupler_.flying_commands();
  o.on_ground = outcome_.touched_down;
  return o;
}

void ApproachAircraft::observe(const ApproachGuidanceParams& p, ApproachPhase phase, WaveOffReason reason,
                               double time_to_go_s, double error_m, std::uint64_t n) noexcept {
  if (done()) return;
  if (time_to_go_s <= p.window_start_s && time_to_go_s > p.window_end_s)
    outcome_.max_abs_error_window_m = std::max(outcome_.max_abs_error_window_m, std::abs(error_m));
  outcome_.phase = phase;
  if (phase == ApproachPhase::kWaveOff) {
    outcome_.waved_off = true;
    outcome_.waveoff_reason = reason;
    outcome_.waveoff_time_to_go_s = time_to_go_s;
    outcome_.samples = n + 1;
  }
}

bool ApproachAircraft::close_interval(std::uint64_t n, double dt_s, double z0_m, double climb0_m_s, double z1_m,
                                      double climb1_m_s, const ApproachGeometry::Angle& wt_next) noexcept {
  const double t = static_cast<double>(n) * dt_s;
  if (!deck_known_) deck_ = deck_at(t);
  const DeckState deck0 = deck_;
  deck_ = deck_at(wt_next);
  deck_known_ = true;
  const double d0 = to_aim_m_;
  to_aim_m_ -= ground_speed_m_s_ * dt_s;
  if (done()) return false;
  const double above0 = z0_m - deck0.height_m;
  const double above1 = z1_m - deck_.height_m;
  if (above1 > 0.0) return false;
  const double f = above0 > 0.0 ? above0 / (above0 - above1) : 0.0;
  const double c0 = climb0_m_s - deck0.rate_m_s;
  const double c1 = climb1_m_s - deck_.rate_m_s;
  outcome_.touched_down = true;
  outcome_.touchdown_time_s = t + f * dt_s;
  outcome_.touchdown_point_m = geometry_.touchdown_point_m(d0 - f * ground_speed_m_s_ * dt_s);
  outcome_.sink_rate_m_s = -(c0 + f * (c1 - c0));
  outcome_.undershoot = outcome_.touchdown_point_m < 0.0;
  outcome_.touchdown_lateral_m = lateral_.y0 + f * (lateral_.y1 - lateral_.y0);
  outcome_.touchdown_crab_rad = lateral_.psi0 + f * (lateral_.psi1 - lateral_.psi0);
  if (geometry_.params().profile == ApproachProfile::kCarrier)
    outcome_.wire = geometry_.wire_caught(outcome_.touchdown_point_m);
  outcome_.samples = n + 1;
  outcome_.phase = ApproachPhase::kTouchdown;
  coupler_.touchdown();
  return true;
}

}  // namespace als
