#include "als/loop/simulated_aircraft.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {

void SimulatedAircraft::Params::validate() const {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  aircraft.validate();
  turbulence.validate();
  radar_noise.validate();
  reference.validate();
  require_closed("initial_altitude_m", initial_altitude_m, -1e5, 1e5);
}

SimulatedAircraft::SimulatedAircraft(const Params& params)
    : params_((params.validate(), params)),
      aircraft_(params.aircraft, params.dt_s),
      turbulence_(params.turbulence, params.dt_s, derive_seed(params.seed, kTurbulenceStream)),
      radar_noise_(params.radar_noise, params.dt_s, derive_seed(params.seed, kRadarNoiseStream)) {
  reset();
}

void SimulatedAircraft::reset() noexcept {
  AircraftModel::State x0 = AircraftModel::State::Zero();
  x0[0] = params_.initial_altitude_m;
  aircraft_.reset(x0);
  turbulence_.reset(derive_seed(params_.seed, kTurbulenceStream));
  radar_noise_.reset(derive_seed(params_.seed, kRadarNoiseStream));
  n_ = 0;
}

}  // namespace als
