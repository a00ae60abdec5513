#include "als/loop/simulated_aircraft.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void SimulatedAircraftParams::validate() const {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  aircraft.validate();
  airframe.validate();
  turbulence.validate();
  radar_noise.validate();
  reference.validate();
  require_closed("initial_altitude_m", initial_altitude_m, -1e5, 1e5);
  if (lateral) {
    if (!airframe.has_lateral()) (void)airframe.coupled_lateral();  // throws, naming the model
    require_closed("lateral_offset_m", lateral_offset_m, -1e5, 1e5);
    require_closed("heading_error_rad", heading_error_rad, -1.0, 1.0);
    require_closed("crosswind_m_s", crosswind_m_s, -100.0, 100.0);
  }
}

}  // namespace als
