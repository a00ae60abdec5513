#include "als/runtime/dds_settings.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als::runtime {

void DdsSettings::validate() const {
  require_closed("domain_id", static_cast<double>(domain_id), 0.0, 230.0);
  require_closed("peer_lease_s", peer_lease_s, 0.0, 3600.0);
  require_closed("offered_lease_s", offered_lease_s, 0.001, 3600.0);
  require_closed("ownership_strength", static_cast<double>(ownership_strength), -2147483648.0, 2147483647.0);
}

}  // namespace als::runtime
