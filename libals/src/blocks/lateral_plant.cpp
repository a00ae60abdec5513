#include "als/blocks/lateral_plant.hpp"

namespace als {

void LateralPlantParams::validate() const {
  require_open_closed("roll_lag_s", roll_lag_s, 0.0, 100.0);
  require_open_closed("airspeed_m_s", airspeed_m_s, 0.0, 1000.0);
}

}  // namespace als
