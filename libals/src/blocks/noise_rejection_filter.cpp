#include "als/blocks/noise_rejection_filter.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void NoiseRejectionFilterParams::validate() const {
  require_open_closed("omega_rad_s", omega_rad_s, 0.0, 1e3);
  require_open_closed("zeta", zeta, 0.0, 10.0);
  require_closed("phi_s", phi_s, -1e3, 1e3);
  require_closed("psi_s2", psi_s2, -1e3, 1e3);
}

}  // namespace als
