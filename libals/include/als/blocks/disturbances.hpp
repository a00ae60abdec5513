#pragma once
// The disturbances of Figure 4, seeded so that the daemon, the simulator and
// the study reproduce each other (model.md, Disturbances).
//
// Turbulence, added to the aircraft's input:
//   w(n) = b w(n−1) + (1 − b) g(n),  b = exp(−ωt Δt),  g ~ N(0, σ²)
// white gaussian noise through a first-order low-pass at ωt = 0.3 rad/s.
//
// Radar noise, added to the measured altitude:
//   noise(n) = A sin(ωn t_n + φ) + σn g'(n),  t_n = n Δt
// a sine in the loop's band plus optional white gaussian noise.

#include <cstdint>

#include "als/blocks/random.hpp"

namespace als {

class Turbulence {
 public:
  struct Params {
    double sigma_rad{0.1};          //!< σ of the white input g [rad], >= 0
    double corner_rad_s{0.3};       //!< ωt, low-pass corner [rad/s], in (0, 1e3]
    void validate() const;
    bool operator==(const Params&) const = default;
  };

  Turbulence() : Turbulence(Params{}, 0.05, 1) {}
  Turbulence(const Params& params, double dt_s, std::uint64_t seed);

  void reset(std::uint64_t seed) noexcept {
    rng_.reseed(seed);
    w_ = 0.0;
  }

  //! w(n) [rad]; call once per sample.
  double step() noexcept { return step_with(rng_.gaussian()); }
  //! step() with the draw g(n) made elsewhere from rng() (the campaign's lanes draw side by side).
  double step_with(double g) noexcept {
    w_ = b_ * w_ + (1.0 - b_) * (sigma_ * g);
    return w_;
  }
  Xoshiro256ss& rng() noexcept { return rng_; }

  double state() const noexcept { return w_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double b_;
  double sigma_;
  Xoshiro256ss rng_;
  double w_{0.0};
};

class RadarNoise {
 public:
  struct Params {
    double sine_amplitude_m{0.5};        //!< A [m], >= 0
    double sine_frequency_rad_s{4.0};    //!< ωn [rad/s], in [0, 1e3]
    double sine_phase_rad{0.0};          //!< φ [rad]
    double white_sigma_m{0.0};           //!< σn of the white part [m], >= 0
    void validate() const;
    bool operator==(const Params&) const = default;
  };

  RadarNoise() : RadarNoise(Params{}, 0.05, 2) {}
  RadarNoise(const Params& params, double dt_s, std::uint64_t seed);

  void reset(std::uint64_t seed) noexcept {
    rng_.reseed(seed);
    n_ = 0;
  }

  //! noise(n) [m] for the next sample n = 0, 1, 2, ...
  double step() noexcept {
    const double sine = sine_m(n_++);
    return sine + white_m();
  }
  //! The sine part A sin(ωn t_n + φ) of sample n [m]: the same for every
  //! radar with these Params.
  double sine_m(std::uint64_t n) const noexcept;
  //! The white part σn g'(n) [m], drawn from this radar's stream (nothing drawn when σn = 0).
  double white_m() noexcept { return params_.white_sigma_m > 0.0 ? params_.white_sigma_m * rng_.gaussian() : 0.0; }

  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double dt_s_;
  Xoshiro256ss rng_;
  std::uint64_t n_{0};
};

}  // namespace als
