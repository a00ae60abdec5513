#include "als/loop/ground_controller.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void GroundController::Params::validate() const {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  tracker.validate();
  controller.validate();
  noise_filter.validate();
  onboard_model.validate();
}

GroundController::GroundController(const Params& params)
    : params_((params.validate(), params)),
      noise_filter_enabled_(params.noise_filter_enabled),
      tracker_(params.tracker, params.dt_s),
      controller_(params.controller, params.dt_s),
      noise_filter_(params.noise_filter, params.onboard_model, params.dt_s) {}

void GroundController::reset(double initial_altitude_m) noexcept {
  tracker_.reset();
  controller_.reset();
  NoiseRejectionFilter::State nrf{};
  nrf.filter[0] = initial_altitude_m;
  nrf.onboard_model[0] = initial_altitude_m;
  noise_filter_.reset(nrf);
}

void GroundController::reset(const State& state) noexcept {
  tracker_.reset(state.tracker);
  controller_.reset(state.controller);
  noise_filter_.reset(state.noise_filter);
}

GroundController::State GroundController::state() const noexcept {
  return State{tracker_.state(), controller_.state(), noise_filter_.state()};
}

}  // namespace als
