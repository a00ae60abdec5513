#pragma once
// Beyond the paper: the cost minimised subject to the paper's own warning,
// made a constraint. NLopt's COBYLA (derivative-free, nonlinear inequality
// constraints) over any subset of the gains, with
//
//   open-loop gain margin  >= min_gain_margin_db
//   open-loop phase margin >= min_phase_margin_deg
//   step overshoot         <= max_overshoot_pct
//
// and the loop stable (an unstable point violates every constraint). The
// Pareto front of J_turb against J_step runs the same optimisation over the
// combined cost as its weight w goes from 0 to 1, each from the start's gains.

#include <functional>
#include <string>
#include <vector>

#include "als/analysis/cost_functions.hpp"
#include "als/analysis/frequency_response.hpp"

namespace als {

struct ConstraintSettings {
  std::vector<Gain> variables{Gain::kKD, Gain::kKI};
  std::vector<double> lower{};        //!< default: 0.01 × start
  std::vector<double> upper{};        //!< default: 100 × start
  double min_gain_margin_db{6.0};     //!< [dB]
  double min_phase_margin_deg{30.0};  //!< [deg]
  double max_overshoot_pct{40.0};     //!< [%]
  double xtol_rel{1e-4};              //!< stop when the variables move less, relatively [-]
  int max_evaluations{300};
};

struct ConstrainedResult {
  ClosedLoop::Params params;
  std::vector<double> values;
  double cost{0.0};
  LoopFigures figures{};
  double overshoot_pct{0.0};
  bool feasible{false};
  int evaluations{0};
  std::string status;
};

ConstrainedResult constrained_optimum(const ClosedLoop::Params& start, const CostFunction& cost,
                                      const ConstraintSettings& s);

struct ParetoPoint {
  double weight;               //!< w
  double turbulence_cost;      //!< J_turb [m²·s]
  double step_cost;            //!< J_step [m²·s]
  ConstrainedResult result;
};

//! points ≥ 2 weights from 0 to 1; cs supplies horizon and seed (its weight
//! and norms are set here: the norms are the start's costs).
//! progress(done, total) after each weight's optimum.
std::vector<ParetoPoint> pareto_front(const ClosedLoop::Params& start, CostSettings cs, const ConstraintSettings& s,
                                      int points, const std::function<void(int, int)>& progress = {});

}  // namespace als
