// The constrained optimiser (NLopt COBYLA) and the Pareto front.

#include "als/analysis/constrained_optimum.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "als/analysis/steepest_descent.hpp"
#include "als/config/config.hpp"

namespace als {
namespace {

ClosedLoop::Params with_filter() {
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  return p;
}

TEST(ConstrainedOptimum, KeepsTheMarginsAndOvershootTheDescentGivesUp) {
  // The unconstrained descent of J_turb (KD, KI) ends at an oscillatory loop;
  // with overshoot <= 40 % and the margins kept, the optimum is feasible and
  // still cheaper than the start (which is feasible: 9.5 dB, 41°, 36.9 %).
  const auto p = with_filter();
  CostSettings cs;
  const CostFunction j = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  ConstraintSettings s;
  const auto r = constrained_optimum(p, j, s);
  EXPECT_TRUE(r.feasible) << r.status;
  EXPECT_GE(r.figures.gain_margin_db, s.min_gain_margin_db - 1e-3);
  EXPECT_GE(r.figures.phase_margin_deg, s.min_phase_margin_deg - 1e-3);
  EXPECT_LE(r.overshoot_pct, s.max_overshoot_pct + 1e-3);
  EXPECT_LT(r.cost, turbulence_cost(p, cs));

  DescentSettings d;
  d.max_iterations = 400;
  const auto free = steepest_descent(p, j, d);
  EXPECT_LE(free.cost, r.cost);  // the constraint costs something
}

TEST(ConstrainedOptimum, HoldsABandwidthAndASettlingTimeWhenAsked) {
  // On the 747 the turbulence cost alone favours a loop that barely acts:
  // its optimum over K0 (the overshoot let go) is the slowest loop the
  // margins allow. A floor on the bandwidth above that optimum's, or a
  // settling time below its, binds: held at the new optimum, which costs more.
  const auto c = load_loop_config(std::nullopt, {"aircraft.model=b747-approach", "controller.k0_rad_per_m=0.004",
                                                  "controller.limit_enabled=true", "controller.limit_rad=0.17453292519943295",
                                                  "controller.anti_windup=true"});
  CostSettings cs;
  const CostFunction j = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  ConstraintSettings s;
  s.variables = {Gain::kK0};
  s.max_overshoot_pct = 60.0;
  const auto loose = constrained_optimum(c.params, j, s);
  ASSERT_TRUE(loose.feasible) << loose.status;
  // So slow a loop may not settle within the step's horizon at all (no
  // settling time): then a bound of 40 s binds it.
  const double settling_bound_s = std::isfinite(loose.step.settling_s) ? loose.step.settling_s - 3.0 : 40.0;
  EXPECT_EQ(constraint_values(s, loose.figures, loose.step).size(), 3U);

  for (const bool bandwidth : {true, false}) {
    ConstraintSettings t = s;
    if (bandwidth) t.min_bandwidth_rad_s = loose.figures.bandwidth_rad_s + 0.03;
    else t.max_settling_s = settling_bound_s;
    const auto tight = constrained_optimum(c.params, j, t);
    const auto g = constraint_values(t, tight.figures, tight.step);
    ASSERT_EQ(g.size(), 4U);
    EXPECT_EQ(g[3].first, bandwidth ? "bandwidth" : "settling");
    EXPECT_GT(constraint_values(t, loose.figures, loose.step)[3].second, 0.0) << "the loose optimum breaks it";
    EXPECT_TRUE(tight.feasible) << tight.status << ": bandwidth " << tight.figures.bandwidth_rad_s
                                << " rad/s, settling " << tight.step.settling_s << " s";
    if (bandwidth) EXPECT_GE(tight.figures.bandwidth_rad_s, t.min_bandwidth_rad_s - 1e-3);
    else EXPECT_LE(tight.step.settling_s, t.max_settling_s + 1e-3);
    EXPECT_GT(tight.values[0], loose.values[0]) << "a faster loop: more gain";
    EXPECT_GT(tight.cost, loose.cost);
  }

  // An unstable loop violates every constraint.
  ConstraintSettings all = s;
  all.min_bandwidth_rad_s = 0.1;
  all.max_settling_s = 100.0;
  for (const auto& [name, v] : constraint_values(all, LoopFigures{}, StepMetrics{})) EXPECT_GT(v, 0.0) << name;
}

TEST(ParetoFront, TradesTurbulenceAgainstStep) {
  CostSettings cs;
  ConstraintSettings s;
  s.max_evaluations = 150;
  const auto front = pareto_front(with_filter(), cs, s, 3);
  ASSERT_EQ(front.size(), 3U);
  EXPECT_EQ(front.front().weight, 0.0);
  EXPECT_EQ(front.back().weight, 1.0);
  // w = 1 minimises turbulence only, w = 0 the step only.
  EXPECT_LE(front.back().turbulence_cost, front.front().turbulence_cost);
  EXPECT_LE(front.front().step_cost, front.back().step_cost);
  for (const auto& pt : front) EXPECT_TRUE(pt.result.feasible) << pt.weight;
}

}  // namespace
}  // namespace als
