#include "als/approach/approach_geometry.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "als/blocks/parameter_error.hpp"

namespace als {

std::string_view to_string(ApproachProfile p) noexcept {
  return p == ApproachProfile::kCarrier ? "carrier" : "runway";
}

ApproachProfile parse_approach_profile(std::string_view name) {
  if (name == "runway") return ApproachProfile::kRunway;
  if (name == "carrier") return ApproachProfile::kCarrier;
  throw std::invalid_argument("unknown approach profile '" + std::string(name) + "': expected runway or carrier");
}

ApproachGeometryParams ApproachGeometryParams::runway() { return {}; }

ApproachGeometryParams ApproachGeometryParams::carrier() {
  ApproachGeometryParams p;
  p.profile = ApproachProfile::kCarrier;
  p.glide_slope_deg = 3.5;
  p.flare_height_m = 0.0;
  p.flare_time_s = 0.0;
  p.deck_heave_amplitude_m = 1.0;
  p.deck_heave_period_s = 9.0;
  // The hook aims half a spacing before the target wire.
  p.aim_point_m = p.first_wire_m + static_cast<double>(p.target_wire - 1) * p.wire_spacing_m - 0.5 * p.wire_spacing_m;
  p.radar_datum_m = 200.0;
  p.deck_angle_deg = 9.0;
  p.ship_speed_m_s = 10.0 * 1852.0 / 3600.0;
  return p;
}

std::uint32_t geometry_digest(const ApproachGeometryParams& g) noexcept {
  std::uint32_t h = 2166136261U;
  const auto mix = [&h](std::uint64_t v) {
    for (int k = 0; k < 8; ++k, v >>= 8) h = (h ^ static_cast<std::uint32_t>(v & 0xFFU)) * 16777619U;
  };
  const auto bits = [](double x) {
    std::uint64_t v;
    static_assert(sizeof v == sizeof x);
    std::memcpy(&v, &x, sizeof v);
    return v;
  };
  mix(static_cast<std::uint64_t>(g.profile));
  for (const double x : {g.glide_slope_deg, g.aim_point_m, g.radar_datum_m, g.flare_height_m, g.flare_time_s,
                         g.touchdown_sink_rate_m_s, g.deck_heave_amplitude_m, g.deck_heave_period_s,
                         g.deck_heave_phase_rad, g.first_wire_m, g.wire_spacing_m})
    mix(bits(x));
  mix(g.wire_count);
  mix(g.target_wire);
  // The moving deck's, only when it moves: a plan for a geometry without one
  // keeps the digest it had before these settings existed.
  if (g.ship_speed_m_s != 0.0 || g.deck_sway_amplitude_m != 0.0)
    for (const double x : {g.deck_angle_deg, g.ship_speed_m_s, g.deck_sway_amplitude_m, g.deck_sway_period_s})
      mix(bits(x));
  return h == 0 ? 1U : h;
}

char* describe(const ApproachGeometryParams& g, char* text, std::size_t size) noexcept {
  std::snprintf(text, size, "%s %.4g° aim %.4g m datum %.6g m", g.profile == ApproachProfile::kCarrier ? "carrier" : "runway",
                g.glide_slope_deg, g.aim_point_m, g.radar_datum_m);
  return text;
}

void ApproachGeometryParams::validate() const {
  require_open_closed("glide_slope_deg", glide_slope_deg, 0.0, 10.0);
  require_closed("aim_point_m", aim_point_m, 0.0, 5000.0);
  require_closed("radar_datum_m", radar_datum_m, aim_point_m, 1e5);
  require_closed("flare_height_m", flare_height_m, 0.0, 100.0);
  require_closed("flare_time_s", flare_time_s, 0.0, 60.0);
  require_open_closed("touchdown_sink_rate_m_s", touchdown_sink_rate_m_s, 0.0, 10.0);
  require_closed("deck_heave_amplitude_m", deck_heave_amplitude_m, 0.0, 20.0);
  require_open_closed("deck_heave_period_s", deck_heave_period_s, 0.0, 1000.0);
  require_closed("deck_heave_phase_rad", deck_heave_phase_rad, -1e3, 1e3);
  require_closed("first_wire_m", first_wire_m, 0.0, 1000.0);
  require_open_closed("wire_spacing_m", wire_spacing_m, 0.0, 100.0);
  require_closed("wire_count", static_cast<double>(wire_count), 1, 10);
  require_closed("target_wire", static_cast<double>(target_wire), 1, static_cast<double>(wire_count));
  require_closed("deck_angle_deg", deck_angle_deg, 0.0, 30.0);
  require_closed("ship_speed_m_s", ship_speed_m_s, 0.0, 30.0);
  require_closed("deck_sway_amplitude_m", deck_sway_amplitude_m, 0.0, 10.0);
  require_open_closed("deck_sway_period_s", deck_sway_period_s, 0.0, 1000.0);
}

ApproachGeometry::ApproachGeometry(const Params& params)
    : params_((params.validate(), params)),
      tan_gamma_(std::tan(params.glide_slope_deg * std::numbers::pi / 180.0)),
      datum_to_aim_m_(params.radar_datum_m - params.aim_point_m),
      omega_rad_s_(2.0 * std::numbers::pi / params.deck_heave_period_s),
      drift_m_s_(params.profile == ApproachProfile::kCarrier
                     ? params.ship_speed_m_s * std::sin(params.deck_angle_deg * std::numbers::pi / 180.0)
                     : 0.0),
      sway_rad_s_(2.0 * std::numbers::pi / params.deck_sway_period_s) {}

double ApproachGeometry::centreline_m(double t_s) const noexcept {
  if (params_.profile != ApproachProfile::kCarrier) return 0.0;
  const double sway = params_.deck_sway_amplitude_m != 0.0 ? params_.deck_sway_amplitude_m * std::sin(sway_rad_s_ * t_s) : 0.0;
  return drift_m_s_ * t_s + sway;
}

double ApproachGeometry::flare_height_m(double ground_speed_m_s) const noexcept {
  if (params_.profile != ApproachProfile::kRunway) return 0.0;
  if (params_.flare_time_s > 0.0) return ground_speed_m_s * tan_gamma_ * params_.flare_time_s;
  return params_.flare_height_m;
}

double ApproachGeometry::flare_tau_s(double flare_height_m, double ground_speed_m_s) const noexcept {
  //   τ = h_f / (V tan γ − v_td): ḣ at entry is the glide slope's
  const double excess_m_s = ground_speed_m_s * tan_gamma_ - params_.touchdown_sink_rate_m_s;
  return excess_m_s > 0.0 ? flare_height_m / excess_m_s : 0.0;
}

ApproachGeometry::Angle ApproachGeometry::deck_angle(double t_s) const noexcept {
  if (!heaves()) return {};
  const double wt = omega_rad_s_ * t_s;
  return {std::sin(wt), std::cos(wt)};
}

ApproachGeometry::Angle ApproachGeometry::phase_angle(double phase_rad) noexcept {
  return {std::sin(phase_rad), std::cos(phase_rad)};
}

double ApproachGeometry::deck_m(const Angle& wt, const Angle& phi) const noexcept {
  if (!heaves()) return 0.0;
  //   z_deck = A (sin ωt cos φ + cos ωt sin φ)
  return params_.deck_heave_amplitude_m * (wt.sin * phi.cos + wt.cos * phi.sin);
}

double ApproachGeometry::deck_rate_m_s(const Angle& wt, const Angle& phi) const noexcept {
  if (!heaves()) return 0.0;
  //   ż_deck = A ω (cos ωt cos φ − sin ωt sin φ)
  return params_.deck_heave_amplitude_m * omega_rad_s_ * (wt.cos * phi.cos - wt.sin * phi.sin);
}

std::uint32_t ApproachGeometry::wire_caught(double touchdown_point_m) const noexcept {
  if (!(touchdown_point_m >= 0.0)) return 0;  // before the ramp: a ramp strike, no wire
  for (std::uint32_t w = 1; w <= params_.wire_count; ++w)
    if (touchdown_point_m <= params_.first_wire_m + static_cast<double>(w - 1) * params_.wire_spacing_m) return w;
  return 0;
}

}  // namespace als
