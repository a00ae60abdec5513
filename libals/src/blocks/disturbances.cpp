#include "als/blocks/disturbances.hpp"

#include <cmath>

#include "als/blocks/parameter_error.hpp"

namespace als {

void Turbulence::Params::validate() const {
  require_closed("sigma_rad", sigma_rad, 0.0, 10.0);
  require_open_closed("corner_rad_s", corner_rad_s, 0.0, 1e3);
}

Turbulence::Turbulence(const Params& params, double dt_s, std::uint64_t seed)
    : params_(params), b_(std::exp(-params.corner_rad_s * dt_s)), sigma_(params.sigma_rad), rng_(seed) {
  params.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

void RadarNoise::Params::validate() const {
  require_closed("sine_amplitude_m", sine_amplitude_m, 0.0, 1e4);
  require_closed("sine_frequency_rad_s", sine_frequency_rad_s, 0.0, 1e3);
  require_closed("sine_phase_rad", sine_phase_rad, -1e3, 1e3);
  require_closed("white_sigma_m", white_sigma_m, 0.0, 1e4);
}

RadarNoise::RadarNoise(const Params& params, double dt_s, std::uint64_t seed)
    : params_(params), dt_s_(dt_s), rng_(seed) {
  params.validate();
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

double RadarNoise::sine_m(std::uint64_t n) const noexcept {
  const double t = static_cast<double>(n) * dt_s_;
  return params_.sine_amplitude_m * std::sin(params_.sine_frequency_rad_s * t + params_.sine_phase_rad);
}

}  // namespace als
