#include "als/blocks/aircraft_model.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void AircraftModelParams::validate() const {
  require_open_closed("gain_m_per_rad_s", gain_m_per_rad_s, 0.0, 1e4);
  require_open_closed("tau1_s", tau1_s, 0.0, 1e3);
  require_open_closed("tau2_s", tau2_s, 0.0, 1e3);
}

}  // namespace als
