#include "als/blocks/lateral_plant.hpp"

#include "als/airframe/longitudinal_airframe.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/rk4.hpp"

namespace als {

void LateralPlantParams::validate() const {
  require_open_closed("roll_lag_s", roll_lag_s, 0.0, 100.0);
  require_open_closed("airspeed_m_s", airspeed_m_s, 0.0, 1000.0);
}

LateralPlant::LateralPlant(const Params& params, double dt_s)
    : params_((params.validate(), params)),
      dt_s_(dt_s),
      inv_lag_(1.0 / params.roll_lag_s),
      turn_gain_(kStandardGravity_m_s2 / params.airspeed_m_s) {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

LateralPlant::State LateralPlant::derivative(const State& x, double bank_cmd_rad, double gust_v_m_s) const noexcept {
  return State((bank_cmd_rad - x[kPhi]) * inv_lag_, turn_gain_ * x[kPhi],
               params_.airspeed_m_s * x[kPsi] + gust_v_m_s);
}

const LateralPlant::State& LateralPlant::advance(double bank_cmd_rad, double gust_v_m_s, double h_s) noexcept {
  x_ = rk4_step(x_, h_s, [&](const State& x) { return derivative(x, bank_cmd_rad, gust_v_m_s); });
  return x_;
}

}  // namespace als
