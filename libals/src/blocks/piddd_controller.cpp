#include "als/blocks/piddd_controller.hpp"

#include <numbers>

#include "als/blocks/parameter_error.hpp"

namespace als {

void PidddController::Params::validate() const {
  require_open_closed("k0_rad_per_m", k0_rad_per_m, 0.0, 1e3);
  require_closed("kp", kp, 0.0, 1e3);
  // KI divides K0 (eq 7): an integral time, strictly positive.
  require_open_closed("ki_s", ki_s, 0.0, 1e4);
  require_closed("kd_s", kd_s, 0.0, 1e3);
  require_closed("kdd_s2", kdd_s2, 0.0, 1e3);
  low_pass.validate();
  require_open_closed("limit_rad", limit_rad, 0.0, std::numbers::pi / 2.0);
}

PidddController::PidddController(const Params& params, double dt_s)
    : params_(params),
      dt_s_(dt_s),
      k0_(params.k0_rad_per_m),
      kp_(params.kp),
      kd_(params.kd_s),
      kdd_(params.kdd_s2),
      k0_over_ki_(params.k0_rad_per_m / params.ki_s),
      limit_enabled_(params.limit_enabled),
      anti_windup_(params.anti_windup),
      limit_(params.limit_rad),
      low_pass_(params.low_pass, dt_s) {
  params.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

}  // namespace als
