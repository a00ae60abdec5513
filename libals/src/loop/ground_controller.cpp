#include "als/loop/ground_controller.hpp"

#include <numbers>
#include <stdexcept>

#include "als/blocks/parameter_error.hpp"

namespace als {

void GroundControllerParams::validate() const {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  tracker.validate();
  controller.validate();
  noise_filter.validate();
  onboard_model.validate();
}

GroundControllerParams lateral_law(const GroundControllerParams& lateral, double dt_s) noexcept {
  GroundControllerParams g = lateral;
  g.dt_s = dt_s;
  return g;
}

void validate_lateral_law(const GroundControllerParams& lateral, double dt_s) {
  lateral_law(lateral, dt_s).validate();
  if (lateral.noise_filter_enabled)
    throw std::invalid_argument("lateral: the noise-rejection filter is the pitch axis's (its onboard model is eq 1)");
}

GroundControllerParams default_lateral_ground() {
  GroundControllerParams g;
  g.tracker.alpha = 0.6834, g.tracker.beta = 0.0360, g.tracker.gamma = 0.005;
  auto& c = g.controller;
  // A type-2 plant (y / φc ≈ g / s² at low frequency) wants phase lead, not
  // an integrator (a third would leave a slow tail): PD, the constrained
  // optimum of the lateral cost on the paper plant's counterpart (GM ≥ 10 dB,
  // PM ≥ 45°, overshoot ≤ 15 %; docs/model.md, "The lateral axis").
  c.k0_rad_per_m = 0.00068;
  c.kp = 0.795;
  c.ki_s = 100.0;
  c.integral_enabled = false;
  c.kd_s = 36.03;
  c.kdd_s2 = 0.0;
  c.low_pass.corner_rad_s = 4.0;
  // The ground never asks for more bank than a coupler passes in capture
  // (25°): a large lock-on offset would otherwise command 38° of the paper
  // plant's counterpart, which has no coupler of its own to clamp it.
  c.limit_enabled = true;
  c.limit_rad = 25.0 * std::numbers::pi / 180.0;
  return g;
}

}  // namespace als
