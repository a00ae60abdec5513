#include "als/config/approach_config.hpp"

#include <cmath>
#include <string>
#include <variant>

#include "als/loop/aircraft_track.hpp"

namespace als {

namespace {

ParameterTable<ApproachConfig> make_approach_table() {
  using C = ApproachConfig;
  ParameterTable<C> t;
  const auto geo = [&](const char* key, const char* unit, const char* what, auto member) {
    t.add("approach", key, unit, what, [member](C& c) { return &(c.guidance.geometry.*member); });
  };
  t.add("approach", "profile", "-", "runway (3°, a flare) or carrier (3.5°, the wires, a heaving deck)",
        [](C& c) { return &c.profile; });
  geo("glide_slope_deg", "deg", "the glide slope's angle γ", &ApproachGeometryParams::glide_slope_deg);
  geo("aim_point_m", "m", "the aim point past the threshold (carrier: the hook's past the ramp)",
      &ApproachGeometryParams::aim_point_m);
  geo("radar_datum_m", "m", "the radar measures range to this point past the threshold or ramp",
      &ApproachGeometryParams::radar_datum_m);
  geo("flare_height_m", "m", "runway: the flare starts at this height (0: no flare)",
      &ApproachGeometryParams::flare_height_m);
  geo("flare_time_s", "s", "runway: or this long before the glide slope's touchdown (0: by height)",
      &ApproachGeometryParams::flare_time_s);
  geo("touchdown_sink_rate_m_s", "m/s", "runway: the flare's design sink rate at touchdown",
      &ApproachGeometryParams::touchdown_sink_rate_m_s);
  geo("deck_heave_amplitude_m", "m", "carrier: the deck's heave amplitude", &ApproachGeometryParams::deck_heave_amplitude_m);
  geo("deck_heave_period_s", "s", "carrier: the heave's period", &ApproachGeometryParams::deck_heave_period_s);
  geo("deck_angle_deg", "deg", "carrier: the angled deck's centreline to port of the keel",
      &ApproachGeometryParams::deck_angle_deg);
  geo("ship_speed_m_s", "m/s", "carrier: the ship's speed along its keel (it carries the centreline across the approach)",
      &ApproachGeometryParams::ship_speed_m_s);
  geo("deck_sway_amplitude_m", "m", "carrier: the deck's sway across the centreline",
      &ApproachGeometryParams::deck_sway_amplitude_m);
  geo("deck_sway_period_s", "s", "carrier: the sway's period", &ApproachGeometryParams::deck_sway_period_s);
  geo("deck_heave_phase_rad", "rad", "carrier: the heave's phase at plan time 0", &ApproachGeometryParams::deck_heave_phase_rad);
  geo("first_wire_m", "m", "carrier: wire 1 past the ramp", &ApproachGeometryParams::first_wire_m);
  geo("wire_spacing_m", "m", "carrier: between wires", &ApproachGeometryParams::wire_spacing_m);
  t.add("approach", "wire_count", "-", "carrier: arresting wires", [](C& c) { return &c.guidance.geometry.wire_count; });
  t.add("approach", "target_wire", "-", "carrier: the wire aimed at", [](C& c) { return &c.guidance.geometry.target_wire; });
  t.add("approach", "intercept_altitude_m", "m", "level at this altitude until the glide slope (0: lock on on the slope)",
        [](C& c) { return &c.guidance.intercept_altitude_m; });
  t.add("approach", "airspeed_m_s", "m/s", "the approach speed", [](C& c) { return &c.airspeed_m_s; });
  t.add("approach", "start_to_aim_m", "m", "lock-on: the distance to the aim point", [](C& c) { return &c.start_to_aim_m; });
  t.add("approach", "max_duration_s", "s", "an approach not ended by then is given up", [](C& c) { return &c.max_duration_s; });
  t.add("approach", "lateral", "-",
        "fly the lateral axis too, [lateral] its law (offline: als-study montecarlo; the daemon and als-sim fly pitch)",
        [](C& c) { return &c.lateral; });
  t.add("approach", "nominal_ground_speed_m_s", "m/s", "the range rate assumed before the radar shows it (default: airspeed − mean headwind)",
        [](C& c) { return &c.guidance.nominal_ground_speed_m_s; });
  t.add("approach", "range_alpha", "-", "α of the range filter", [](C& c) { return &c.guidance.range_alpha; });
  t.add("approach", "range_beta", "-", "β of the range filter", [](C& c) { return &c.guidance.range_beta; });
  t.add("approach", "dmc_start_s", "s", "time to go of the 10-second signal and deck-motion compensation",
        [](C& c) { return &c.guidance.dmc_start_s; });
  t.add("approach", "dmc_fade_s", "s", "deck-motion compensation rises to full over this", [](C& c) { return &c.guidance.dmc_fade_s; });
  t.add("approach", "dmc_gain", "-", "the share of the predicted heave followed", [](C& c) { return &c.guidance.dmc_gain; });
  t.add("approach", "dmc_lead_s", "s", "the heave is predicted this far ahead, against the loop's lag",
        [](C& c) { return &c.guidance.dmc_lead_s; });
  t.add("approach", "tilt_after_s", "s", "the aircraft uncouples when no command arrived for this long (ACLS: 2 s)",
        [](C& c) { return &c.coupler.tilt_after_s; });
  t.add("approach", "bank_limit_rad", "rad", "the aircraft's coupler flies at most this bank in capture (25°)",
        [](C& c) { return &c.coupler.bank_limit_rad; });
  t.add("approach", "final_bank_limit_rad", "rad",
        "... and at most this from the ten-second phase on, near the ground (10°)",
        [](C& c) { return &c.coupler.final_bank_limit_rad; });
  t.add("waveoff", "window_start_s", "s", "automatic wave-off from this time to go (ACLS: 12.5 s)",
        [](C& c) { return &c.guidance.window_start_s; });
  t.add("waveoff", "window_end_s", "s", "... until this one (ACLS: 1.5 s)", [](C& c) { return &c.guidance.window_end_s; });
  t.add("waveoff", "max_altitude_error_m", "m", "|e| beyond this in the window waves off",
        [](C& c) { return &c.guidance.max_altitude_error_m; });
  t.add("waveoff", "max_sink_rate_m_s", "m/s", "sinking faster in the window waves off",
        [](C& c) { return &c.guidance.max_sink_rate_m_s; });
  t.add("waveoff", "max_lateral_error_m", "m",
        "the lateral track's deviation beyond this in the window waves off (0: no lateral limit)",
        [](C& c) { return &c.guidance.max_lateral_error_m; });
  t.add("waveoff", "climb_rate_m_s", "m/s", "the go-around's climb", [](C& c) { return &c.guidance.waveoff_climb_rate_m_s; });
  t.add("montecarlo", "gain_dispersion", "-", "G within ± this fraction", [](C& c) { return &c.campaign.gain_dispersion; });
  t.add("montecarlo", "tau1_dispersion", "-", "τ1 within ± this fraction", [](C& c) { return &c.campaign.tau1_dispersion; });
  t.add("montecarlo", "tau2_dispersion", "-", "τ2 within ± this fraction", [](C& c) { return &c.campaign.tau2_dispersion; });
  t.add("montecarlo", "offset_sigma_m", "m", "σ of the lock-on offset from the reference", [](C& c) { return &c.campaign.offset_sigma_m; });
  t.add("montecarlo", "headwind_mean_m_s", "m/s", "mean headwind (negative: tailwind)", [](C& c) { return &c.campaign.headwind_mean_m_s; });
  t.add("montecarlo", "headwind_sigma_m_s", "m/s", "σ of the headwind", [](C& c) { return &c.campaign.headwind_sigma_m_s; });
  t.add("montecarlo", "wind", "-",
        "headwind (gaussian: headwind_mean_m_s, headwind_sigma_m_s) or speed-direction (a speed and a direction inside "
        "the demonstration envelope)",
        [](C& c) { return &c.campaign_wind; });
  t.add("montecarlo", "wind_speed_max_m_s", "m/s", "speed-direction: the wind's speed uniform up to this",
        [](C& c) { return &c.campaign.wind_speed_max_m_s; });
  t.add("montecarlo", "max_headwind_m_s", "m/s", "speed-direction: the envelope's headwind (AC 20-57A: 25 kt)",
        [](C& c) { return &c.campaign.max_headwind_m_s; });
  t.add("montecarlo", "max_tailwind_m_s", "m/s", "speed-direction: ... tailwind (10 kt)",
        [](C& c) { return &c.campaign.max_tailwind_m_s; });
  t.add("montecarlo", "max_crosswind_m_s", "m/s", "speed-direction: ... crosswind (15 kt; flown with approach.lateral)",
        [](C& c) { return &c.campaign.max_crosswind_m_s; });
  t.add("montecarlo", "crosswind_sigma_m_s", "m/s", "headwind: σ of a gaussian crosswind (+ from the right)",
        [](C& c) { return &c.campaign.crosswind_sigma_m_s; });
  t.add("montecarlo", "lateral_offset_sigma_m", "m", "σ of the lock-on's offset right of the course",
        [](C& c) { return &c.campaign.lateral_offset_sigma_m; });
  t.add("montecarlo", "heading_error_sigma_rad", "rad", "σ of the lock-on's heading error",
        [](C& c) { return &c.campaign.heading_error_sigma_rad; });
  t.add("montecarlo", "mass_dispersion", "-", "an airframe's weight within ± this fraction (approach speed ∝ √weight)",
        [](C& c) { return &c.campaign.mass_dispersion; });
  t.add("montecarlo", "cg_dispersion_mac", "-", "an airframe's c.g. within ± this fraction of the chord",
        [](C& c) { return &c.campaign.cg_dispersion_mac; });
  t.add("montecarlo", "turbulence_w20_min_m_s", "m/s", "an airframe's Dryden W20 uniform from this",
        [](C& c) { return &c.campaign.turbulence_w20_min_m_s; });
  t.add("montecarlo", "turbulence_w20_max_m_s", "m/s", "... to this (0: the air's air.w20_m_s for every run)",
        [](C& c) { return &c.campaign.turbulence_w20_max_m_s; });
  t.add("montecarlo", "shear_probability", "-", "an airframe's run flies the shear profile (8 kt per 100 ft below 200 ft)",
        [](C& c) { return &c.campaign.shear_probability; });
  t.add("montecarlo", "radar_sigma_max_m", "m", "σ of the radar noise's white part uniform up to this per run (0: radar_noise.white_sigma_m)",
        [](C& c) { return &c.campaign.radar_sigma_max_m; });
  t.add("montecarlo", "deck_phase_dispersed", "-", "carrier: the heave's phase uniform per approach",
        [](C& c) { return &c.campaign.deck_phase_dispersed; });
  t.add("certification", "short_limit_m", "m", "touchdown short of this past the threshold (carrier: the ramp) is short",
        [](C& c) { return &c.campaign.short_limit_m; });
  t.add("certification", "long_limit_m", "m", "touchdown beyond this is long (carrier: past the last wire)",
        [](C& c) { return &c.campaign.long_limit_m; });
  t.add("certification", "max_sink_rate_m_s", "m/s", "a touchdown sinking faster is hard",
        [](C& c) { return &c.campaign.max_sink_rate_m_s; });
  t.add("certification", "lateral_limit_m", "m",
        "the lateral touchdowns' mean ± 2σ within this of the centreline (AC 20-57A: 27 ft)",
        [](C& c) { return &c.campaign.lateral_limit_m; });
  t.add("certification", "probability_limit", "-", "each event at most this probability (AC 120-28D: 1e-6)",
        [](C& c) { return &c.campaign.probability_limit; });
  return t;
}

}  // namespace

const ParameterTable<ApproachConfig>& approach_parameter_table() {
  static const auto table = make_approach_table();
  return table;
}

ApproachConfig ApproachConfig::defaults(const std::string& profile) {
  require_one_of("approach.profile", profile, {"runway", "carrier"});
  ApproachConfig c;
  c.profile = profile;
  // The flare's following error reaches 4 m in its last seconds.
  if (profile == "runway") c.guidance.max_altitude_error_m = 6.0;
  if (profile == "carrier") {
    c.guidance.geometry = ApproachGeometryParams::carrier();
    c.guidance.intercept_altitude_m = 0.0;
    c.airspeed_m_s = 65.0;
    c.campaign.headwind_mean_m_s = 13.0;  // the wind over the deck: about 25 kt
    c.campaign.headwind_sigma_m_s = 3.0;
    c.campaign.short_limit_m = 0.0;       // the ramp
    c.campaign.max_sink_rate_m_s = 7.6;   // 25 ft/s, a carrier aircraft's gear
  }
  return c;
}

void ApproachConfig::finalize(const LoopConfig& loop) {
  const auto base = defaults(profile);
  const auto& table = approach_parameter_table();
  const auto is_set = [&](const std::string& k) { return explicitly_set.count(k) != 0; };
  for (const auto& e : table.entries()) {
    if (is_set(e.name())) continue;
    std::visit([&](auto* to) { *to = *std::get<std::remove_reference_t<decltype(to)>>(e.ref(const_cast<ApproachConfig*>(&base))); },
               e.ref(this));
  }
  auto& g = guidance.geometry;
  g.profile = parse_approach_profile(profile);
  if (g.profile == ApproachProfile::kCarrier) {
    if (!is_set("approach.aim_point_m"))
      g.aim_point_m = g.first_wire_m + static_cast<double>(g.target_wire - 1) * g.wire_spacing_m - 0.5 * g.wire_spacing_m;
    if (!is_set("certification.long_limit_m"))
      campaign.long_limit_m = g.first_wire_m + static_cast<double>(g.wire_count - 1) * g.wire_spacing_m;
  }
  // An airframe flies its data set's trim airspeed, and a flare its
  // ground's loop follows: the paper plant's (30 m, 0.6 m/s) leaves the 747
  // 6 m below it 2 s out (a wave-off), from 25 m its approaches land.
  if (const auto& air = loop.params.airframe; !air.paper()) {
    if (!is_set("approach.flare_height_m")) g.flare_height_m = kAirframeFlareHeight_m;
    if (!is_set("approach.touchdown_sink_rate_m_s")) g.touchdown_sink_rate_m_s = kAirframeFlareSinkRate_m_s;
    const double trim = air.coupled().airframe.flight.airspeed_m_s;
    if (!is_set("approach.airspeed_m_s")) airspeed_m_s = trim;
    else if (std::abs(airspeed_m_s - trim) > 1e-9)
      throw ConfigError("approach.airspeed_m_s = " + std::to_string(airspeed_m_s) + ": aircraft.model \"" + air.model +
                        "\" flies its trim airspeed, " + std::to_string(trim) + " m/s (leave the key out)");
  }
  validate_section("montecarlo", [&] { campaign.wind = parse_campaign_wind(campaign_wind); });
  // A speed-direction wind's headwind has no one mean: the range filter starts from the still air's.
  if (!is_set("approach.nominal_ground_speed_m_s"))
    guidance.nominal_ground_speed_m_s =
        airspeed_m_s - (campaign.wind == CampaignWind::kHeadwind ? campaign.headwind_mean_m_s : 0.0);
  guidance.dt_s = loop.params.ground.dt_s;
  validate_section("approach", [&] { g.validate(); });
  validate_section("approach", [&] { coupler.validate(); });
  validate_section("approach", [&] {
    require_open_closed("airspeed_m_s", airspeed_m_s, 0.0, 500.0);
    require_open_closed("start_to_aim_m", start_to_aim_m, 0.0, 1e5);
    require_open_closed("max_duration_s", max_duration_s, 0.0, 1e5);
  });
  validate_section("approach", [&] { guidance.validate(); });
  validate_section("montecarlo", [&] { campaign.validate(); });
  if (loop.params.airframe.paper() && (campaign.mass_dispersion != 0.0 || campaign.cg_dispersion_mac != 0.0))
    throw ConfigError("montecarlo.mass_dispersion = " + std::to_string(campaign.mass_dispersion) +
                      ", cg_dispersion_mac = " + std::to_string(campaign.cg_dispersion_mac) +
                      ": aircraft.model \"paper\" has no weight or c.g. (it disperses G, τ1, τ2); expected 0");
  if (loop.params.airframe.paper() && (campaign.turbulence_w20_max_m_s != 0.0 || campaign.shear_probability != 0.0))
    throw ConfigError("montecarlo.turbulence_w20_max_m_s = " + std::to_string(campaign.turbulence_w20_max_m_s) +
                      ", shear_probability = " + std::to_string(campaign.shear_probability) +
                      ": aircraft.model \"paper\" flies the paper's input turbulence and no mean wind; expected 0");
  // Every program takes this section; what an airframe's approach needs of
  // the air is checked where an approach is flown (flight()), not here.
  LoopConfig on_paper_plant = loop;
  on_paper_plant.params.airframe = {};
  flight(on_paper_plant).validate();
}

ApproachFlightParams ApproachConfig::flight(const LoopConfig& loop) const {
  // An airframe flies the campaign's headwind as its mean wind's reference:
  // a calm profile would drop it, and the approach's altitude is the height
  // above the runway, so the air's heights need no offset.
  if (const auto& air = loop.params.airframe; !air.paper()) {
    if (air.wind == "calm" && campaign.wind == CampaignWind::kSpeedDirection && campaign.wind_speed_max_m_s != 0.0)
      throw ConfigError("air.wind = \"calm\" with montecarlo.wind = \"speed-direction\", wind_speed_max_m_s = " +
                        std::to_string(campaign.wind_speed_max_m_s) + ": with aircraft.model \"" + air.model +
                        "\" the headwind is the reference of air.wind's profile; set air.wind = \"logarithmic\" "
                        "(or \"shear\"), or wind_speed_max_m_s = 0");
    if (air.wind == "calm" && campaign.wind == CampaignWind::kHeadwind &&
        (campaign.headwind_mean_m_s != 0.0 || campaign.headwind_sigma_m_s != 0.0))
      throw ConfigError("air.wind = \"calm\" with montecarlo.headwind_mean_m_s = " +
                        std::to_string(campaign.headwind_mean_m_s) + ", headwind_sigma_m_s = " +
                        std::to_string(campaign.headwind_sigma_m_s) + ": with aircraft.model \"" + air.model +
                        "\" the headwind is the reference of air.wind's profile; set air.wind = \"logarithmic\" "
                        "(or \"shear\"), or both to 0");
    if (air.height_offset_m != 0.0)
      throw ConfigError("air.height_offset_m = " + std::to_string(air.height_offset_m) +
                        ": an approach's altitude is the height above the runway; expected 0");
  }
  ApproachFlightParams f;
  f.ground = loop.params.ground;
  f.guidance = guidance;
  f.guidance.dt_s = loop.params.ground.dt_s;
  f.coupler = coupler;
  f.turbulence = loop.params.turbulence;
  f.radar_noise = loop.params.radar_noise;
  f.turbulence_enabled = true;
  f.radar_noise_enabled = true;
  f.airframe = loop.params.airframe;
  f.acquire_samples = AircraftTrack::Params{}.acquire_samples;
  f.airspeed_m_s = airspeed_m_s;
  f.start_to_aim_m = start_to_aim_m;
  f.max_duration_s = max_duration_s;
  f.lateral = lateral;
  f.lateral_ground = loop.params.lateral_ground;
  return f;
}


}  // namespace als
