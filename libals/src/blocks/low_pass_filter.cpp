#include "als/blocks/low_pass_filter.hpp"

#include <cmath>

#include "als/blocks/parameter_error.hpp"

namespace als {

void LowPassFilter::Params::validate() const {
  require_open_closed("omega_c_rad_s", corner_rad_s, 0.0, 1e4);
}

LowPassFilter::LowPassFilter(const Params& params, double dt_s)
    : params_(params), a_(std::exp(-dt_s * params.corner_rad_s)) {
  params.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

}  // namespace als
