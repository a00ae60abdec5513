#include "als/approach/approach_flight.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void ApproachFlightParams::validate() const {
  ground.validate();
  guidance.validate();
  coupler.validate();
  turbulence.validate();
  radar_noise.validate();
  airframe.validate();
  if (guidance.dt_s != ground.dt_s) throw ParameterError("guidance.dt_s", guidance.dt_s, "equal to the loop's Δt");
  require_closed("acquire_samples", static_cast<double>(acquire_samples), 1, 1000);
  require_open_closed("airspeed_m_s", airspeed_m_s, 0.0, 500.0);
  require_open_closed("start_to_aim_m", start_to_aim_m, 0.0, 1e5);
  require_open_closed("max_duration_s", max_duration_s, 0.0, 1e5);
  if (lateral) {
    validate_lateral_law(lateral_ground, ground.dt_s);
    if (!airframe.has_lateral()) (void)airframe.coupled_lateral();  // throws, naming the model
  }
}

AirframeChoice airframe_of_run(const AirframeChoice& air, const ApproachRun& r) {
  AirframeChoice a = air;
  a.wind_m_s = r.headwind_m_s;
  a.mass_scale = air.mass_scale * r.mass_scale;
  a.cg_shift_mac = air.cg_shift_mac + r.cg_shift_mac;
  if (r.w20_m_s >= 0.0) a.w20_m_s = r.w20_m_s;
  if (r.shear) a.wind = "shear";
  return a;
}

ApproachOutcome fly_approach(const ApproachFlightParams& params, const ApproachRun& run) {
  ApproachFlight flight(params, std::span<const ApproachRun>(&run, 1));
  return flight.fly()[0];
}

}  // namespace als
