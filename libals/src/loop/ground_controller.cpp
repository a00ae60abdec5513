#include "als/loop/ground_controller.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void GroundControllerParams::validate() const {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  tracker.validate();
  controller.validate();
  noise_filter.validate();
  onboard_model.validate();
}

}  // namespace als
