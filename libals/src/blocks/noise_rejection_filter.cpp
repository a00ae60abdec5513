#include "als/blocks/noise_rejection_filter.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void NoiseRejectionFilter::Params::validate() const {
  require_open_closed("omega_rad_s", omega_rad_s, 0.0, 1e3);
  require_open_closed("zeta", zeta, 0.0, 10.0);
  require_closed("phi_s", phi_s, -1e3, 1e3);
  require_closed("psi_s2", psi_s2, -1e3, 1e3);
}

NoiseRejectionFilter::NoiseRejectionFilter(const Params& params, const AircraftModel::Params& aircraft,
                                           double dt_s)
    : params_(params),
      dt_s_(dt_s),
      w2_(params.omega_rad_s * params.omega_rad_s),
      two_zeta_w_(2.0 * params.zeta * params.omega_rad_s),
      phi_w2_(params.phi_s * params.omega_rad_s * params.omega_rad_s),
      psi_w2_(params.psi_s2 * params.omega_rad_s * params.omega_rad_s),
      model_(aircraft, dt_s) {
  params.validate();
}

}  // namespace als
