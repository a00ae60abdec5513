#pragma once
// Frequency-domain figures of the loop (Table 1, Figures 5–6), both margin
// conventions of model.md:
//
//   closed-loop reading (T = z / r): GM = −|T| (dB) where ∠T falls through
//     −180°; PM = 180° + ∠T where |T| falls back through 0 dB; bandwidth where
//     |T| first falls to −3 dB; peak = max |T|.
//   open loop (L, broken at e): GM = −|L| (dB) where ∠L falls through −180°;
//     PM = 180° + ∠L where |L| falls through 0 dB.
//
// Crossings are interpolated linearly in log ω between grid points. An
// unstable loop (a pole on or outside the unit circle) has no figures: they
// are reported as NaN with stable = false, never as numbers.

#include <complex>
#include <functional>
#include <vector>

#include "als/analysis/linear_loop.hpp"

namespace als {

struct LoopFigures {
  bool stable{false};
  double spectral_radius{0.0};         //!< largest |pole| of the closed loop [-]
  double gain_margin_db{0.0};          //!< open loop [dB]
  double phase_crossover_rad_s{0.0};   //!< where ∠L = −180° [rad/s]
  double phase_margin_deg{0.0};        //!< open loop [deg]
  double gain_crossover_rad_s{0.0};    //!< where |L| = 0 dB [rad/s]
  double cl_gain_margin_db{0.0};       //!< closed-loop reading [dB]
  double cl_phase_crossover_rad_s{0.0};
  double cl_phase_margin_deg{0.0};     //!< closed-loop reading [deg]
  double cl_gain_crossover_rad_s{0.0};
  double bandwidth_rad_s{0.0};         //!< −3 dB [rad/s]
  double peak_db{0.0};                 //!< max |T| [dB]
  double peak_rad_s{0.0};              //!< where [rad/s]
};

//! n points log-spaced over [lo, hi].
std::vector<double> log_grid(double lo_rad_s, double hi_rad_s, std::size_t n);

//! A response sampled on a grid: ω, magnitude [dB], unwrapped phase [deg].
struct Bode {
  std::vector<double> omega_rad_s, magnitude_db, phase_deg;
};
//! first_phase_max_deg: the unwrapped phase starts in (first − 360°, first].
Bode to_bode(const std::vector<double>& omega, const std::vector<std::complex<double>>& h, double first_phase_max_deg);

//! Figures from T and L sampled on the same grid (exact or swept).
LoopFigures figures_from(const Bode& T, const Bode& L);

//! Exact figures: the linearised loop on a dense grid (0.01 rad/s to Nyquist).
LoopFigures loop_figures(const ClosedLoop::Params& params, std::size_t points = 4000,
                         LoopAxis axis = LoopAxis::kPitch);

}  // namespace als
