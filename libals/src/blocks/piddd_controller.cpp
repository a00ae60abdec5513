#include "als/blocks/piddd_controller.hpp"

#include <numbers>

#include "als/blocks/parameter_error.hpp"

namespace als {

void PidddParams::validate() const {
  require_open_closed("k0_rad_per_m", k0_rad_per_m, 0.0, 1e3);
  require_closed("kp", kp, 0.0, 1e3);
  // KI divides K0 (eq 7): an integral time, strictly positive.
  require_open_closed("ki_s", ki_s, 0.0, 1e4);
  require_closed("kd_s", kd_s, 0.0, 1e3);
  require_closed("kdd_s2", kdd_s2, 0.0, 1e3);
  low_pass.validate();
  require_open_closed("limit_rad", limit_rad, 0.0, std::numbers::pi / 2.0);
}

}  // namespace als
