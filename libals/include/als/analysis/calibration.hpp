#pragma once
// Calibration: fit chosen parameters so that the loop's figures hit target
// values (Table 1's four numbers, a flight test's margins, a step's
// overshoot), as the paper matched its simulation to flight-test data.
//
//   minimise Σ_k ((f_k(θ) − t_k) / s_k)²   over θ within bounds
//
// f_k a figure of the loop (frequency or step), t_k its target, s_k its scale
// (|t_k|, or 1 where the target is 0). NLopt's BOBYQA (derivative-free,
// bounded); an unstable point, or one missing a figure, is penalised.

#include <functional>
#include <string>
#include <vector>

#include "als/analysis/cost_functions.hpp"

namespace als {

struct CalibrationTarget {
  std::string figure;  //!< one of calibration_figures()
  double value;        //!< the target, in the figure's unit
};

//! gain_margin_db, phase_margin_deg, gain_crossover_rad_s, phase_crossover_rad_s,
//! cl_gain_margin_db, cl_phase_margin_deg, bandwidth_rad_s, peak_db,
//! peak_rad_s, overshoot_pct, rise_10_90_s, settling_s.
const std::vector<std::string>& calibration_figures();

struct CalibrationResult {
  ClosedLoop::Params params;
  std::vector<double> values;      //!< the fitted variables
  std::vector<double> achieved;    //!< each target's figure at the fit
  std::vector<double> residuals;   //!< achieved − target
  double objective{0.0};           //!< Σ of the scaled squared residuals
  int evaluations{0};
  std::string status;
};

//! Throws std::invalid_argument for an unknown figure or no targets.
CalibrationResult calibrate(const ClosedLoop::Params& start, const std::vector<Gain>& variables,
                            const std::vector<CalibrationTarget>& targets, int max_evaluations = 400,
                            const std::function<void(int evaluations, double best_objective)>& progress = {});

}  // namespace als
