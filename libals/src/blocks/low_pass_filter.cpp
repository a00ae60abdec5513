#include "als/blocks/low_pass_filter.hpp"

namespace als {

void LowPassFilterParams::validate() const {
  require_open_closed("omega_c_rad_s", corner_rad_s, 0.0, 1e4);
}

}  // namespace als
