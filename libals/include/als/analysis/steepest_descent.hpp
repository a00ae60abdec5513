#pragma once
// The paper's optimiser (its "gradient method or method of steepest
// descent"), with the rules it leaves unsaid made explicit:
//
//   variables   any subset of K0, KP, KI, KD, KDD, α, β, γ, ωc, each on a log
//               scale relative to its start so one step size fits all and a
//               gain stays positive: x_i = x_i,0 · e^(u_i), u starts at 0.
//               (Scaling by the start value alone, u_i = x_i / x_i,0, made the
//               J_turb valley from KD 1, KI 15 so narrow that 400 steps had not
//               reached its floor; on the log scale 17 steps do.)
//   gradient    central differences, ∂J/∂u_i ≈ (J(u + h e_i) − J(u − h e_i)) / 2h;
//               one-sided where a probe leaves the bounds or the stable region.
//               The 2n probes are independent: one call of a BatchCostFunction
//               (with batched(kind, s), kBatchLanes loops per step)
//   step        u ← u − s g / |g|, clamped to the bounds; accepted only if the
//               loop stays stable and J falls. A rejected step halves s
//               (backtracking: a step into an unstable loop costs +inf and is
//               rejected like any other); an accepted one grows s by 1.5
//   stop        s < min_step, or J fell by less than rel_tolerance × J in an
//               accepted step, or max_iterations
//
// Where a descent stops depends on these settings (model.md: the step cost
// keeps falling as KI grows): the result reports them and the stop reason.

#include <functional>
#include <string>
#include <vector>

#include "als/analysis/cost_functions.hpp"

namespace als {

struct DescentSettings {
  std::vector<Gain> variables{Gain::kKD, Gain::kKI};
  std::vector<double> lower{};      //!< bounds per variable, in the variable's units (default: 0.01 × start)
  std::vector<double> upper{};      //!< (default: 100 × start)
  double initial_step{0.2};         //!< s₀, in units of u (a relative change) [-]
  double min_step{1e-4};            //!< stop when s falls below [-]
  double gradient_step{1e-3};       //!< h [-]
  double rel_tolerance{1e-6};       //!< stop when an accepted step gains less [-]
  int max_iterations{200};
};

struct DescentResult {
  ClosedLoop::Params params;        //!< the optimised loop
  std::vector<double> values;       //!< the variables' final values
  double initial_cost{0.0}, cost{0.0};
  int iterations{0};
  int evaluations{0};
  std::string stop_reason;
  std::vector<double> cost_history; //!< J after each accepted step
};

//! progress(iteration, cost, values) after each accepted step.
DescentResult steepest_descent(const ClosedLoop::Params& start, const BatchCostFunction& cost, DescentSettings s,
                               const std::function<void(int, double, const std::vector<double>&)>& progress = {});
//! The same with a one-set cost (the probes one by one).
DescentResult steepest_descent(const ClosedLoop::Params& start, const CostFunction& cost, DescentSettings s,
                               const std::function<void(int, double, const std::vector<double>&)>& progress = {});

}  // namespace als
