#include "als/loop/closed_loop.hpp"

#include <stdexcept>
#include <string>

#include "als/blocks/parameter_error.hpp"

namespace als {

SimulatedAircraftParams ClosedLoopParams::world() const {
  SimulatedAircraftParams w;
  w.dt_s = ground.dt_s;
  w.aircraft = aircraft;
  w.airframe = airframe;
  w.turbulence = turbulence;
  w.radar_noise = radar_noise;
  w.turbulence_enabled = turbulence_enabled;
  w.radar_noise_enabled = radar_noise_enabled;
  w.reference = reference;
  w.initial_altitude_m = initial_altitude_m;
  w.seed = seed;
  return w;
}

GroundControllerParams ClosedLoopParams::lateral() const { return lateral_law(lateral_ground, ground.dt_s); }

void ClosedLoopParams::validate() const {
  ground.validate();
  validate_lateral_law(lateral_ground, ground.dt_s);
  world().validate();
}

namespace {
constexpr std::string_view kScenarioNames[] = {"step", "turbulence", "sine", "ramp", "open-loop-step", "glide"};
}

Scenario parse_scenario(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kScenarioNames); ++i)
    if (name == kScenarioNames[i]) return static_cast<Scenario>(i);
  std::string names;
  for (auto n : kScenarioNames) names += (names.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown scenario '" + std::string(name) + "': expected one of " + names);
}

DisturbanceOverride::Mode parse_disturbance_mode(std::string_view name) {
  if (name == "scenario") return DisturbanceOverride::Mode::kScenario;
  if (name == "on") return DisturbanceOverride::Mode::kOn;
  if (name == "off") return DisturbanceOverride::Mode::kOff;
  throw std::invalid_argument("unknown disturbance mode '" + std::string(name) + "': expected one of scenario, on, off");
}

std::string_view to_string(Scenario scenario) noexcept {
  return kScenarioNames[static_cast<std::size_t>(scenario)];
}

void ScenarioParams::validate() const {
  require_closed("step_height_m", step_height_m, -1e5, 1e5);
  require_closed("sine_amplitude_m", sine_amplitude_m, 0.0, 1e5);
  require_closed("sine_frequency_rad_s", sine_frequency_rad_s, 0.0, 1e3);
  require_closed("ramp_rate_m_s", ramp_rate_m_s, -1e3, 1e3);
  require_closed("glide_start_m", glide_start_m, 0.0, 1e4);
  require_closed("glide_hold_s", glide_hold_s, 0.0, 1e4);
  require_closed("glide_rate_m_s", glide_rate_m_s, -1e2, -1e-3);
  require_open_closed("duration_s", duration_s, 0.0, 1e7);
}

ClosedLoop::Params make_scenario(Scenario scenario, const ClosedLoop::Params& base,
                                 const ScenarioParams& settings, DisturbanceOverride disturbances) {
  settings.validate();
  ClosedLoop::Params p = base;
  p.seed = settings.seed;
  p.open_loop = false;
  p.reference = Reference{};
  p.initial_altitude_m = 0.0;
  bool turbulence = false;
  bool noise = false;
  switch (scenario) {
    case Scenario::kStep:
      p.reference.kind = Reference::Kind::kStep;
      p.reference.step_height_m = settings.step_height_m;
      break;
    case Scenario::kTurbulence:
      p.reference.kind = Reference::Kind::kHold;  // zero command: the paper's turbulence response
      turbulence = true;
      noise = true;
      break;
    case Scenario::kSine:
      p.reference.kind = Reference::Kind::kSine;
      p.reference.sine_amplitude_m = settings.sine_amplitude_m;
      p.reference.sine_frequency_rad_s = settings.sine_frequency_rad_s;
      break;
    case Scenario::kRamp:
      p.reference.kind = Reference::Kind::kRamp;
      p.reference.ramp_rate_m_s = settings.ramp_rate_m_s;
      break;
    case Scenario::kOpenLoopStep:
      p.reference.kind = Reference::Kind::kStep;
      p.reference.step_height_m = settings.step_height_m;
      p.open_loop = true;
      break;
    case Scenario::kGlide:
      p.reference.kind = Reference::Kind::kRamp;
      p.reference.start_m = settings.glide_start_m;
      p.reference.start_time_s = settings.glide_hold_s;
      p.reference.ramp_rate_m_s = settings.glide_rate_m_s;
      p.reference.ramp_clamped = true;
      p.reference.ramp_end_m = 0.0;
      p.initial_altitude_m = settings.glide_start_m;
      turbulence = true;
      noise = true;
      break;
  }
  auto pick = [](DisturbanceOverride::Mode m, bool scenario_default) {
    return m == DisturbanceOverride::Mode::kScenario ? scenario_default : m == DisturbanceOverride::Mode::kOn;
  };
  p.turbulence_enabled = pick(disturbances.turbulence, turbulence);
  p.radar_noise_enabled = pick(disturbances.radar_noise, noise);
  p.validate();
  return p;
}

}  // namespace als
