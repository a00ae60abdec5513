// The constrained optimiser (NLopt COBYLA) and the Pareto front.

#include "als/analysis/constrained_optimum.hpp"

#include <gtest/gtest.h>

#include "als/analysis/steepest_descent.hpp"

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
