#pragma once
// Beyond the paper: the cost minimised subject to the paper's own warning,
// made a constraint. NLopt's COBYLA (derivative-free, nonlinear inequality
// constraints) over any subset of the gains, with
//
//   open-loop gain margin  >= min_gain_margin_db
//   open-loop phase margin >= min_phase_margin_deg
//   step overshoot         <= max_overshoot_pct
//   closed-loop bandwidth  >= min_bandwidth_rad_s   (when > 0)
//   step settling (±5 %)   <= max_settling_s        (when finite)
//
// and the loop stable (an unstable point violates every constraint). The
// Pareto front of J_turb against J_step runs the same optimisation over the
// combined cost as its weight w goes from 0 to 1, each from the start's gains.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "als/analysis/cost_functions.hpp"
#include "als/analysis/frequency_response.hpp"
#include "als/analysis/step_metrics.hpp"

namespace als {

struct ConstraintSettings {
  //! The loop the variables, the margins and the step belong to: the pitch
  //! axis's (ground) or the lateral one's (lateral_ground).
  LoopAxis axis{LoopAxis::kPitch};
  std::vector<Gain> variables{Gain::kKD, Gain::kKI};
  std::vector<double> lower{};        //!< default: 0.01 × start
  std::vector<double> upper{};        //!< default: 100 × start
  double min_gain_margin_db{6.0};     //!< [dB]
  double min_phase_margin_deg{30.0};  //!< [deg]
  double max_overshoot_pct{40.0};     //!< [%]
  //! The loop must follow its reference, not only ride the gusts out (a
  //! turbulence cost alone favours a loop that barely acts): 0, none.
  double min_bandwidth_rad_s{0.0};    //!< closed loop, −3 dB [rad/s]
  double max_settling_s{std::numeric_limits<double>::infinity()};  //!< unit step, ±5 % [s]; ∞: none
  double xtol_rel{1e-4};              //!< stop when the variables move less, relatively [-]
  int max_evaluations{300};
};

struct ConstrainedResult {
  ClosedLoop::Params params;
  std::vector<double> values;
  double cost{0.0};
  LoopFigures figures{};
  double overshoot_pct{0.0};
  StepMetrics step{};  //!< the unit step's figures (60 s)
  bool feasible{false};
  int evaluations{0};
  std::string status;
};

ConstrainedResult constrained_optimum(const ClosedLoop::Params& start, const CostFunction& cost,
                                      const ConstraintSettings& s);

//! Each constraint of s at a loop's figures, as g ≤ 0 when it holds (the
//! form COBYLA takes), by name: "gain_margin", "phase_margin", "overshoot",
//! and "bandwidth" and "settling" when set. An unstable loop violates each.
std::vector<std::pair<std::string, double>> constraint_values(const ConstraintSettings& s, const LoopFigures& f,
                                                              const StepMetrics& step);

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
