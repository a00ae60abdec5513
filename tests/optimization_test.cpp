// Costs (eqs 12–13, combined) and the steepest descent with its stability
// backtracking.

#include "als/analysis/steepest_descent.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace als {
namespace {

TEST(Costs, AreTheSummarysFiguresAndInfiniteWhenUnstable) {
  const ClosedLoop::Params p;
  CostSettings s;
  // als-study summary: eq 13 = 2.887, eq 12 = 0.226 m²·s over 60 s, seed 1.
  EXPECT_NEAR(step_cost(p, s), 2.887, 5e-4);
  EXPECT_NEAR(turbulence_cost(p, s), 0.226, 5e-4);
  s.turbulence_norm = turbulence_cost(p, s);
  s.step_norm = step_cost(p, s);
  EXPECT_NEAR(combined_cost(p, s), 1.0, 1e-12);  // normalised at the start
  auto unstable = p;
  unstable.ground.controller.k0_rad_per_m = 1.0;
  EXPECT_FALSE(is_stable(unstable));
  EXPECT_TRUE(std::isinf(turbulence_cost(unstable, s)));
  EXPECT_TRUE(std::isinf(combined_cost(unstable, s)));
}

TEST(Gains, NamesRoundTrip) {
  for (auto g : {Gain::kK0, Gain::kKP, Gain::kKI, Gain::kKD, Gain::kKDD, Gain::kAlpha, Gain::kBeta, Gain::kGamma,
                 Gain::kOmegaC})
    EXPECT_EQ(parse_gain(to_string(g)), g);
  EXPECT_THROW(parse_gain("kx"), std::invalid_argument);
}

TEST(SteepestDescent, FindsTheMinimumOfAKnownBowl) {
  // J = (KD − 3)² + ((KI − 10)/5)²: minimum at KD = 3 s, KI = 10 s.
  const CostFunction bowl = [](const ClosedLoop::Params& p) {
    const double kd = p.ground.controller.kd_s, ki = p.ground.controller.ki_s;
    return (kd - 3) * (kd - 3) + (ki - 10) * (ki - 10) / 25.0;
  };
  DescentSettings s;
  s.rel_tolerance = 0.0;
  s.min_step = 1e-7;
  s.max_iterations = 2000;
  const auto r = steepest_descent(ClosedLoop::Params{}, bowl, s);
  EXPECT_NEAR(r.values[0], 3.0, 1e-3) << r.stop_reason;
  EXPECT_NEAR(r.values[1], 10.0, 5e-3);
  EXPECT_LT(r.cost, 1e-5);
}

TEST(SteepestDescent, NeverStepsIntoTheInfiniteRegion) {
  // J falls as KD falls, but is +inf (an "unstable loop") below KD = 0.5 s.
  const CostFunction wall = [](const ClosedLoop::Params& p) {
    const double kd = p.ground.controller.kd_s;
    return kd < 0.5 ? std::numeric_limits<double>::infinity() : kd;
  };
  DescentSettings s;
  s.variables = {Gain::kKD};
  s.min_step = 1e-6;
  const auto r = steepest_descent(ClosedLoop::Params{}, wall, s);
  EXPECT_GE(r.values[0], 0.5);
  EXPECT_NEAR(r.values[0], 0.5, 1e-3) << r.stop_reason;
  for (double j : r.cost_history) EXPECT_TRUE(std::isfinite(j));
}

TEST(SteepestDescent, ReducesTheTurbulenceCostAndStaysStable) {
  // The paper's first optimisation: J_turb over KD and KI from the original
  // gains. It reports a 47 % reduction (401.4 -> 210.7) with its own
  // disturbances; ours must at least fall by a tenth and stay stable.
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  CostSettings cs;
  const CostFunction j = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  DescentSettings s;
  s.max_iterations = 15;
  const auto r = steepest_descent(p, j, s);
  EXPECT_LT(r.cost, 0.9 * r.initial_cost) << r.stop_reason;
  EXPECT_TRUE(is_stable(r.params));
  for (std::size_t i = 1; i < r.cost_history.size(); ++i) EXPECT_LT(r.cost_history[i], r.cost_history[i - 1]);
}

}  // namespace
}  // namespace als
