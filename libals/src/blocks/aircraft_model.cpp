#include "als/blocks/aircraft_model.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void AircraftModel::Params::validate() const {
  require_open_closed("gain_m_per_rad_s", gain_m_per_rad_s, 0.0, 1e4);
  require_open_closed("tau1_s", tau1_s, 0.0, 1e3);
  require_open_closed("tau2_s", tau2_s, 0.0, 1e3);
}

AircraftModel::AircraftModel(const Params& params, double dt_s)
    : params_(params),
      dt_s_(dt_s),
      gain_(params.gain_m_per_rad_s),
      tau_sum_(params.tau1_s + params.tau2_s),
      inv_tau_product_(1.0 / (params.tau1_s * params.tau2_s)) {
  params.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

}  // namespace als
