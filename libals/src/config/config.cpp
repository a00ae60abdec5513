#include "als/config/config.hpp"

#include "als/airframe/coupled_airframe.hpp"

namespace als {
namespace {

ParameterTable<LoopConfig> make_loop_table() {
  using C = LoopConfig;
  ParameterTable<C> t;
  t.add("loop", "dt_s", "s", "sample period Δt; the radar's period (model.md: 0.05)",
        [](C& c) { return &c.params.ground.dt_s; });

  t.add("aircraft", "gain_m_per_rad_s", "m/(s·rad)", "G of eq 1: climb rate per unit pitch command",
        [](C& c) { return &c.params.aircraft.gain_m_per_rad_s; });
  t.add("aircraft", "tau1_s", "s", "τ1 of eq 1", [](C& c) { return &c.params.aircraft.tau1_s; });
  t.add("aircraft", "tau2_s", "s", "τ2 of eq 1", [](C& c) { return &c.params.aircraft.tau2_s; });
  t.add("aircraft", "model", "-", "paper (eq 1, the three keys above) or an airframe: b747-approach, b747-cr2144-fc2",
        [](C& c) { return &c.params.airframe.model; });

  // The inner loops an airframe's autopilot closes (not the paper's plant).
  const auto ap = [](C& c) -> CoupledAirframeParams& { return c.params.airframe.autopilot; };
  t.add("autopilot", "pitch_cmd_limit_rad", "rad", "the coupler's bound on the ground's pitch command, about trim",
        [ap](C& c) { return &ap(c).pitch_cmd_limit_rad; });
  t.add("autopilot", "pitch_cmd_rate_limit_rad_s", "rad/s", "the coupler's rate limit on the attitude command",
        [ap](C& c) { return &ap(c).pitch_cmd_rate_limit_rad_s; });
  t.add("autopilot", "pitch_cmd_lag_s", "s", "the coupler's lag below its rate limit",
        [ap](C& c) { return &ap(c).pitch_cmd_lag_s; });
  t.add("autopilot", "pitch_gain", "rad/rad", "pitch-attitude hold: elevator per pitch error",
        [ap](C& c) { return &ap(c).pitch_gain; });
  t.add("autopilot", "pitch_rate_gain_s", "rad/(rad/s)", "pitch-attitude hold: elevator per pitch rate",
        [ap](C& c) { return &ap(c).pitch_rate_gain_s; });
  t.add("autopilot", "pitch_integral_gain_1_s", "rad/(rad s)", "pitch-attitude hold: elevator per integrated pitch error",
        [ap](C& c) { return &ap(c).pitch_integral_gain_1_s; });
  t.add("autopilot", "elevator_lag_s", "s", "elevator actuator time constant", [ap](C& c) { return &ap(c).elevator_lag_s; });
  t.add("autopilot", "elevator_limit_rad", "rad", "elevator travel about trim", [ap](C& c) { return &ap(c).elevator_limit_rad; });
  t.add("autopilot", "elevator_rate_limit_rad_s", "rad/s", "elevator rate limit",
        [ap](C& c) { return &ap(c).elevator_rate_limit_rad_s; });
  t.add("autopilot", "autothrottle", "-", "hold the trim airspeed with thrust (off: the phugoid is the airframe's)",
        [ap](C& c) { return &ap(c).autothrottle; });
  t.add("autopilot", "speed_gain_1_s", "1/s", "autothrottle: acceleration per airspeed error",
        [ap](C& c) { return &ap(c).speed_gain_1_s; });
  t.add("autopilot", "speed_integral_gain_1_s2", "1/s²", "autothrottle: acceleration per integrated airspeed error",
        [ap](C& c) { return &ap(c).speed_integral_gain_1_s2; });
  t.add("autopilot", "engine_lag_s", "s", "engine spool-up time constant", [ap](C& c) { return &ap(c).engine_lag_s; });
  t.add("autopilot", "thrust_idle_n", "N", "idle thrust, all engines", [ap](C& c) { return &ap(c).thrust_idle_n; });
  t.add("autopilot", "thrust_max_n", "N", "maximum thrust, all engines", [ap](C& c) { return &ap(c).thrust_max_n; });

  // The air an airframe flies (the paper's plant has [turbulence] instead).
  t.add("air", "w20_m_s", "m/s", "Dryden turbulence: the wind at 20 ft (light 7.72, moderate 15.43, severe 23.15)",
        [](C& c) { return &c.params.airframe.w20_m_s; });
  t.add("air", "turbulence_spec", "-", "Dryden scales: mil-f-8785c or mil-hdbk-1797",
        [](C& c) { return &c.params.airframe.turbulence_spec; });
  t.add("air", "wind", "-", "mean wind: calm, logarithmic (MIL-F-8785C) or shear (AC 20-57A)",
        [](C& c) { return &c.params.airframe.wind; });
  t.add("air", "wind_m_s", "m/s", "the mean wind's W20 (logarithmic) or W200 (shear), + from ahead",
        [](C& c) { return &c.params.airframe.wind_m_s; });
  t.add("air", "shear_1_s", "1/s", "shear: headwind lost per height lost below 200 ft (8 kt per 100 ft)",
        [](C& c) { return &c.params.airframe.shear_1_s; });
  t.add("air", "height_offset_m", "m",
        "the height above ground of altitude 0 (0: the runway; the path's height where the altitude is a deviation)",
        [](C& c) { return &c.params.airframe.height_offset_m; });

  t.add("tracker", "alpha", "-", "α of eq 3, position weight", [](C& c) { return &c.params.ground.tracker.alpha; });
  t.add("tracker", "beta", "-", "β of eq 4, rate weight", [](C& c) { return &c.params.ground.tracker.beta; });
  t.add("tracker", "gamma", "-", "γ of eqs 5–6, acceleration weight",
        [](C& c) { return &c.params.ground.tracker.gamma; });

  t.add("controller", "k0_rad_per_m", "rad/m", "K0 of eqs 7–8, encompassing gain",
        [](C& c) { return &c.params.ground.controller.k0_rad_per_m; });
  t.add("controller", "kp", "-", "KP of eq 8, proportional gain", [](C& c) { return &c.params.ground.controller.kp; });
  t.add("controller", "ki_s", "s", "KI of eq 7, integral time (K0/KI)",
        [](C& c) { return &c.params.ground.controller.ki_s; });
  t.add("controller", "kd_s", "s", "KD of eq 8, derivative gain", [](C& c) { return &c.params.ground.controller.kd_s; });
  t.add("controller", "kdd_s2", "s²", "KDD of eq 8, double-derivative gain",
        [](C& c) { return &c.params.ground.controller.kdd_s2; });
  t.add("controller", "omega_c_rad_s", "rad/s", "ωc of eq 9, low-pass break frequency",
        [](C& c) { return &c.params.ground.controller.low_pass.corner_rad_s; });
  t.add("controller", "limit_enabled", "-", "clamp |δc| to limit_rad (not in the paper)",
        [](C& c) { return &c.params.ground.controller.limit_enabled; });
  t.add("controller", "limit_rad", "rad", "pitch command limit", [](C& c) { return &c.params.ground.controller.limit_rad; });
  t.add("controller", "anti_windup", "-", "freeze the integrator while the limit holds (not in the paper)",
        [](C& c) { return &c.params.ground.controller.anti_windup; });

  // The lateral axis: the same α-β-γ filter and PIDDD on the lateral
  // deviation, commanding a bank angle; its Δt is the loop's.
  const auto lg = [](C& c) -> GroundControllerParams& { return c.params.lateral_ground; };
  t.add("lateral", "alpha", "-", "α-β-γ of the lateral deviation: position weight",
        [lg](C& c) { return &lg(c).tracker.alpha; });
  t.add("lateral", "beta", "-", "rate weight", [lg](C& c) { return &lg(c).tracker.beta; });
  t.add("lateral", "gamma", "-", "acceleration weight", [lg](C& c) { return &lg(c).tracker.gamma; });
  t.add("lateral", "k0_rad_per_m", "rad/m", "K0 of the bank law: bank per metre of lateral error",
        [lg](C& c) { return &lg(c).controller.k0_rad_per_m; });
  t.add("lateral", "kp", "-", "KP of the bank law", [lg](C& c) { return &lg(c).controller.kp; });
  t.add("lateral", "ki_s", "s", "KI of the bank law, integral time (K0/KI)", [lg](C& c) { return &lg(c).controller.ki_s; });
  t.add("lateral", "integral_enabled", "-", "the bank law's integral (off: PD+DD; the plant integrates twice)",
        [lg](C& c) { return &lg(c).controller.integral_enabled; });
  t.add("lateral", "kd_s", "s", "KD of the bank law", [lg](C& c) { return &lg(c).controller.kd_s; });
  t.add("lateral", "kdd_s2", "s²", "KDD of the bank law", [lg](C& c) { return &lg(c).controller.kdd_s2; });
  t.add("lateral", "omega_c_rad_s", "rad/s", "ωc of the bank law's low-pass output",
        [lg](C& c) { return &lg(c).controller.low_pass.corner_rad_s; });
  t.add("lateral", "limit_enabled", "-", "clamp the ground's |bank command| to limit_rad",
        [lg](C& c) { return &lg(c).controller.limit_enabled; });
  t.add("lateral", "limit_rad", "rad", "the ground's bank command limit", [lg](C& c) { return &lg(c).controller.limit_rad; });
  t.add("lateral", "anti_windup", "-", "freeze the integrator while the limit holds",
        [lg](C& c) { return &lg(c).controller.anti_windup; });
  t.add("lateral", "roll_lag_s", "s", "the paper plant's lateral counterpart: its bank's time constant",
        [](C& c) { return &c.params.airframe.lateral_plant.roll_lag_s; });
  t.add("lateral", "airspeed_m_s", "m/s", "the paper plant's lateral counterpart: its airspeed (turn rate g φ / V)",
        [](C& c) { return &c.params.airframe.lateral_plant.airspeed_m_s; });

  // The lateral inner loops of an airframe's autopilot.
  const auto lap = [](C& c) -> CoupledLateralAirframeParams& { return c.params.airframe.lateral_autopilot; };
  t.add("lateral_autopilot", "bank_cmd_limit_rad", "rad", "the coupler's bound on the ground's bank command",
        [lap](C& c) { return &lap(c).bank_cmd_limit_rad; });
  t.add("lateral_autopilot", "bank_cmd_rate_limit_rad_s", "rad/s", "the coupler's roll-rate limit on the bank command",
        [lap](C& c) { return &lap(c).bank_cmd_rate_limit_rad_s; });
  t.add("lateral_autopilot", "bank_cmd_lag_s", "s", "the coupler's lag below its rate limit",
        [lap](C& c) { return &lap(c).bank_cmd_lag_s; });
  t.add("lateral_autopilot", "bank_gain", "rad/rad", "bank hold: aileron per bank error",
        [lap](C& c) { return &lap(c).bank_gain; });
  t.add("lateral_autopilot", "roll_rate_gain_s", "rad/(rad/s)", "bank hold: aileron per roll rate",
        [lap](C& c) { return &lap(c).roll_rate_gain_s; });
  t.add("lateral_autopilot", "aileron_lag_s", "s", "aileron actuator time constant",
        [lap](C& c) { return &lap(c).aileron_lag_s; });
  t.add("lateral_autopilot", "aileron_limit_rad", "rad", "aileron travel", [lap](C& c) { return &lap(c).aileron_limit_rad; });
  t.add("lateral_autopilot", "aileron_rate_limit_rad_s", "rad/s", "aileron rate limit",
        [lap](C& c) { return &lap(c).aileron_rate_limit_rad_s; });
  t.add("lateral_autopilot", "yaw_damper_gain_s", "rad/(rad/s)", "yaw damper: rudder per washed-out yaw rate",
        [lap](C& c) { return &lap(c).yaw_damper_gain_s; });
  t.add("lateral_autopilot", "yaw_damper_washout_s", "s", "yaw damper: washout time constant",
        [lap](C& c) { return &lap(c).yaw_damper_washout_s; });
  t.add("lateral_autopilot", "rudder_lag_s", "s", "rudder actuator time constant",
        [lap](C& c) { return &lap(c).rudder_lag_s; });
  t.add("lateral_autopilot", "rudder_limit_rad", "rad", "rudder travel", [lap](C& c) { return &lap(c).rudder_limit_rad; });
  t.add("lateral_autopilot", "rudder_rate_limit_rad_s", "rad/s", "rudder rate limit",
        [lap](C& c) { return &lap(c).rudder_rate_limit_rad_s; });

  t.add("noise_filter", "enabled", "-", "use the noise-rejection filter of eqs 10–11",
        [](C& c) { return &c.params.ground.noise_filter_enabled; });
  t.add("noise_filter", "omega_rad_s", "rad/s", "ω of eq 10", [](C& c) { return &c.params.ground.noise_filter.omega_rad_s; });
  t.add("noise_filter", "zeta", "-", "ζ of eq 10", [](C& c) { return &c.params.ground.noise_filter.zeta; });
  t.add("noise_filter", "phi_s", "s", "Φ of eq 10, rate-path gain (2ζ/ω for unit gain)",
        [](C& c) { return &c.params.ground.noise_filter.phi_s; });
  t.add("noise_filter", "psi_s2", "s²", "Ψ of eq 10, acceleration-path gain (1/ω² for unit gain)",
        [](C& c) { return &c.params.ground.noise_filter.psi_s2; });

  t.add("onboard_model", "gain_m_per_rad_s", "m/(s·rad)", "G of the filter's model copy (default: the aircraft's)",
        [](C& c) { return &c.params.ground.onboard_model.gain_m_per_rad_s; });
  t.add("onboard_model", "tau1_s", "s", "τ1 of the model copy (default: the aircraft's)",
        [](C& c) { return &c.params.ground.onboard_model.tau1_s; });
  t.add("onboard_model", "tau2_s", "s", "τ2 of the model copy (default: the aircraft's)",
        [](C& c) { return &c.params.ground.onboard_model.tau2_s; });

  t.add("turbulence", "sigma_rad", "rad", "σ of the white gaussian input g(n)",
        [](C& c) { return &c.params.turbulence.sigma_rad; });
  t.add("turbulence", "corner_rad_s", "rad/s", "low-pass corner of the turbulence filter (paper: 0.30)",
        [](C& c) { return &c.params.turbulence.corner_rad_s; });

  t.add("radar_noise", "sine_amplitude_m", "m", "amplitude of the sine noise",
        [](C& c) { return &c.params.radar_noise.sine_amplitude_m; });
  t.add("radar_noise", "sine_frequency_rad_s", "rad/s", "frequency of the sine noise (loop band 0.1–5)",
        [](C& c) { return &c.params.radar_noise.sine_frequency_rad_s; });
  t.add("radar_noise", "sine_phase_rad", "rad", "phase of the sine noise at t = 0",
        [](C& c) { return &c.params.radar_noise.sine_phase_rad; });
  t.add("radar_noise", "white_sigma_m", "m", "σ of the added white gaussian noise",
        [](C& c) { return &c.params.radar_noise.white_sigma_m; });

  t.add("scenario", "step_height_m", "m", "step size (open-loop-step: the input in rad)",
        [](C& c) { return &c.scenario.step_height_m; });
  t.add("scenario", "sine_amplitude_m", "m", "sine command amplitude", [](C& c) { return &c.scenario.sine_amplitude_m; });
  t.add("scenario", "sine_frequency_rad_s", "rad/s", "sine command frequency",
        [](C& c) { return &c.scenario.sine_frequency_rad_s; });
  t.add("scenario", "ramp_rate_m_s", "m/s", "ramp command rate (negative: descent)",
        [](C& c) { return &c.scenario.ramp_rate_m_s; });
  t.add("scenario", "glide_start_m", "m", "glide: approach altitude at the start",
        [](C& c) { return &c.scenario.glide_start_m; });
  t.add("scenario", "glide_hold_s", "s", "glide: level flight before the descent",
        [](C& c) { return &c.scenario.glide_hold_s; });
  t.add("scenario", "glide_rate_m_s", "m/s", "glide: descent rate (−3 m/s: 3° at 57 m/s)",
        [](C& c) { return &c.scenario.glide_rate_m_s; });
  t.add("scenario", "duration_s", "s", "run length", [](C& c) { return &c.scenario.duration_s; });
  t.add("scenario", "seed", "-", "master seed of the turbulence and radar-noise streams",
        [](C& c) { return &c.scenario.seed; });
  return t;
}

}  // namespace

const ParameterTable<LoopConfig>& loop_parameter_table() {
  static const ParameterTable<LoopConfig> table = make_loop_table();
  return table;
}

void require_one_of(std::string_view key, const std::string& value, std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (auto a : allowed) {
    if (value == a) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw ConfigError(std::string(key) + " = \"" + value + "\": expected one of " + list);
}

void LoopConfig::finalize() {
  bool onboard_set = false;
  for (const auto& k : explicitly_set) onboard_set = onboard_set || k.rfind("onboard_model.", 0) == 0;
  if (!onboard_set) params.ground.onboard_model = params.aircraft;
  params.seed = scenario.seed;

  validate_section("loop", [&] {
    if (!(params.ground.dt_s > 0.0 && params.ground.dt_s <= 10.0))
      throw ParameterError("dt_s", params.ground.dt_s, "a value in (0, 10]");
  });
  validate_section("aircraft", [&] {
    params.aircraft.validate();
    if (!params.airframe.paper()) params.airframe.coupled();  // the model exists
  });
  validate_section("autopilot", [&] { if (!params.airframe.paper()) params.airframe.coupled().validate(); });
  validate_section("air", [&] {
    params.airframe.dryden().validate();
    params.airframe.wind_profile().validate();
  });
  validate_section("tracker", [&] { params.ground.tracker.validate(); });
  validate_section("controller", [&] { params.ground.controller.validate(); });
  validate_section("lateral", [&] {
    params.lateral().validate();
    params.airframe.lateral_plant.validate();
  });
  validate_section("lateral_autopilot", [&] {
    if (!params.airframe.paper() && params.airframe.has_lateral()) params.airframe.coupled_lateral().validate();
  });
  validate_section("noise_filter", [&] { params.ground.noise_filter.validate(); });
  validate_section("onboard_model", [&] { params.ground.onboard_model.validate(); });
  validate_section("turbulence", [&] { params.turbulence.validate(); });
  validate_section("radar_noise", [&] { params.radar_noise.validate(); });
  validate_section("scenario", [&] { scenario.validate(); });
}

LoopConfig load_loop_config(const std::optional<std::string>& config_path,
                            const std::vector<std::string>& overrides) {
  LoopConfig config;
  config.explicitly_set = load_settings(loop_parameter_table(), config, config_path, overrides);
  config.finalize();
  return config;
}

}  // namespace als
