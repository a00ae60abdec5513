// The batched loop (lanes.hpp): kBatchLanes loops in one ClosedLoopT, each
// lane equal bit for bit to the scalar ClosedLoop on its Params, and the
// batched costs and surfaces equal to the one-set ones.

#include <array>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "als/analysis/cost_functions.hpp"
#include "als/analysis/steepest_descent.hpp"
#include "als/analysis/surface.hpp"
#include "als/blocks/lanes.hpp"
#include "als/loop/closed_loop.hpp"

namespace als {
namespace {

// Eight ground settings that differ in every gain a lane may carry.
std::array<ClosedLoop::Params, kBatchLanes> lane_sets(const ClosedLoop::Params& base) {
  std::array<ClosedLoop::Params, kBatchLanes> sets;
  for (std::size_t l = 0; l < kBatchLanes; ++l) {
    auto& p = sets[l];
    p = base;
    const double f = 1.0 + 0.1 * static_cast<double>(l);
    p.ground.controller.k0_rad_per_m *= f;
    p.ground.controller.kp *= 2.0 - f * 0.5;
    p.ground.controller.ki_s = 2.0 + 2.0 * static_cast<double>(l);
    p.ground.controller.kd_s = 0.5 + 0.8 * static_cast<double>(l);
    p.ground.controller.kdd_s2 = 0.001 * f;
    p.ground.controller.low_pass.corner_rad_s = 2.0 + 0.3 * static_cast<double>(l);
    p.ground.tracker.alpha = 0.4 + 0.07 * static_cast<double>(l);
    p.ground.tracker.beta = 0.02 + 0.01 * static_cast<double>(l);
    p.ground.tracker.gamma = 0.001 * static_cast<double>(l);
  }
  return sets;
}

void expect_lanes_equal_scalar(const ClosedLoop::Params& base, std::uint64_t samples) {
  const auto sets = lane_sets(base);
  ClosedLoopT<BatchScalar> batch(sets);
  std::vector<ClosedLoop> scalar(sets.begin(), sets.end());
  for (std::uint64_t n = 0; n < samples; ++n) {
    const auto b = batch.step();
    for (std::size_t l = 0; l < kBatchLanes; ++l) {
      const auto s = scalar[l].step();
      // EXPECT_EQ on doubles: the same bits, not merely close.
      ASSERT_EQ(lane(b.altitude_m, l), s.altitude_m) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.measured_m, l), s.measured_m) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.position_m, l), s.position_m) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.error_m, l), s.error_m) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.ze_m, l), s.ze_m) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.error_rate_m_s, l), s.error_rate_m_s) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.error_acc_m_s2, l), s.error_acc_m_s2) << "lane " << l << " sample " << n;
      ASSERT_EQ(lane(b.pitch_cmd_rad, l), s.pitch_cmd_rad) << "lane " << l << " sample " << n;
      ASSERT_EQ(b.turbulence_rad, s.turbulence_rad);
      ASSERT_EQ(b.noise_m, s.noise_m);
      ASSERT_EQ(b.reference_m, s.reference_m);
    }
  }
  for (std::size_t l = 0; l < kBatchLanes; ++l) {
    const auto gs = scalar[l].ground().state();
    const auto gb = batch.ground().state();
    EXPECT_EQ(lane(gb.controller.integral_rad, l), gs.controller.integral_rad);
    EXPECT_EQ(lane(gb.controller.saturated, l), gs.controller.saturated);
    EXPECT_EQ(lane(gb.noise_filter.filter[0], l), gs.noise_filter.filter[0]);
    EXPECT_EQ(lane(gb.noise_filter.onboard_model[2], l), gs.noise_filter.onboard_model[2]);
  }
}

TEST(Lanes, EachLaneOfTheBatchedLoopIsTheScalarLoopBitForBit) {
  ClosedLoop::Params base;
  base.ground.noise_filter_enabled = true;
  ScenarioParams sp;
  expect_lanes_equal_scalar(make_scenario(Scenario::kTurbulence, base, sp), 2000);
  expect_lanes_equal_scalar(make_scenario(Scenario::kStep, base, sp), 600);
  base.ground.noise_filter_enabled = false;
  expect_lanes_equal_scalar(make_scenario(Scenario::kGlide, base, sp), 1200);
}

TEST(Lanes, TheCommandLimitAndAntiWindupActLaneByLane) {
  // A 3 m step against a 0.1 rad limit: some lanes saturate and hold their
  // integrators while others do not, at different samples.
  ClosedLoop::Params base;
  base.ground.controller.limit_enabled = true;
  base.ground.controller.anti_windup = true;
  base.ground.controller.limit_rad = 0.1;
  ScenarioParams sp;
  sp.step_height_m = 3.0;
  const auto p = make_scenario(Scenario::kStep, base, sp);
  expect_lanes_equal_scalar(p, 1500);
  // The case is not vacuous: lanes saturate, and not all at once.
  ClosedLoopT<BatchScalar> batch(lane_sets(p));
  std::size_t mixed = 0;
  for (int n = 0; n < 1500; ++n) {
    batch.step();
    const auto sat = batch.ground().controller().state().saturated;
    std::size_t on = 0;
    for (std::size_t l = 0; l < kBatchLanes; ++l) on += lane(sat, l) ? 1U : 0U;
    mixed += (on > 0 && on < kBatchLanes) ? 1U : 0U;
  }
  EXPECT_GT(mixed, 10U);
}

TEST(Lanes, LanesMustShareTheWorldAndTheLimit) {
  ClosedLoop::Params base;
  auto sets = lane_sets(base);
  sets[3].seed = 7;
  EXPECT_THROW(ClosedLoopT<BatchScalar>{sets}, std::invalid_argument);
  sets = lane_sets(base);
  sets[5].aircraft.tau1_s = 2.0;
  EXPECT_THROW(ClosedLoopT<BatchScalar>{sets}, std::invalid_argument);
  sets = lane_sets(base);
  sets[1].ground.controller.limit_enabled = true;
  EXPECT_THROW(ClosedLoopT<BatchScalar>{sets}, std::invalid_argument);
  sets = lane_sets(base);
  sets[2].ground.noise_filter_enabled = true;
  EXPECT_THROW(ClosedLoopT<BatchScalar>{sets}, std::invalid_argument);
  // A bad gain in any lane is refused like the scalar loop refuses it.
  sets = lane_sets(base);
  sets[7].ground.tracker.alpha = 2.5;
  EXPECT_THROW(ClosedLoopT<BatchScalar>{sets}, ParameterError);
  // Wrong lane count.
  EXPECT_THROW(ClosedLoopT<BatchScalar>(std::span<const ClosedLoop::Params>(sets.data(), 3)), std::invalid_argument);
}

TEST(Lanes, BatchCostsEqualTheOneSetCosts) {
  ClosedLoop::Params base;
  base.ground.noise_filter_enabled = true;
  CostSettings cs;
  cs.horizon_s = 20.0;
  cs.weight = 0.3;
  cs.turbulence_norm = 0.4;
  cs.step_norm = 1.7;
  // Eleven sets: one full group of eight and a padded one, and an unstable set.
  std::vector<ClosedLoop::Params> sets;
  for (const auto& p : lane_sets(base)) sets.push_back(p);
  for (const auto& p : lane_sets(base)) {
    if (sets.size() == 11) break;
    auto q = p;
    q.ground.controller.kd_s += 0.25;
    sets.push_back(q);
  }
  sets[9].ground.controller.k0_rad_per_m = 5.0;  // far too much gain
  ASSERT_FALSE(is_stable(sets[9]));
  for (auto kind : {CostKind::kTurbulence, CostKind::kStep, CostKind::kCombined}) {
    const auto j = batch_costs(kind, sets, cs);  // 10 stable: a batch of 8, then 2 scalar loops
    ASSERT_EQ(j.size(), sets.size());
    for (std::size_t i = 0; i < sets.size(); ++i)
      EXPECT_EQ(j[i], cost_of(kind, sets[i], cs)) << to_string(kind) << " set " << i;
    EXPECT_EQ(j[9], std::numeric_limits<double>::infinity());
    // One set (scalar) and three (a batch padded with five copies).
    for (std::size_t count : {1U, 3U}) {
      const auto part = batch_costs(kind, std::span(sets.data(), count), cs);
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(part[i], j[i]) << to_string(kind) << " of " << count;
    }
  }
  EXPECT_EQ(cost_of(CostKind::kTurbulence, sets[0], cs), turbulence_cost(sets[0], cs));
  EXPECT_EQ(parse_cost_kind("combined"), CostKind::kCombined);
  EXPECT_THROW(parse_cost_kind("bogus"), std::invalid_argument);
}

TEST(Lanes, TheBatchedSurfaceIsTheOneSetSurface) {
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  CostSettings cs;
  cs.horizon_s = 20.0;
  const CostFunction one = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  // 7 × 5 = 35 points: groups of eight with a short last one, refused and
  // unstable points among them.
  const Axis ki{Gain::kKI, 0.0, 15.0, 7}, kd{Gain::kKD, 0.0, 15.0, 5};
  const auto a = cost_surface(p, one, ki, kd, 1);
  const auto b = cost_surface(p, CostKind::kTurbulence, cs, ki, kd, 2);
  const auto c = cost_surface(p, batched(CostKind::kTurbulence, cs), ki, kd, 1);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  std::size_t stable = 0, unstable = 0;  // unstable: accepted by the blocks, not flown
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].valid, b[k].valid);
    EXPECT_EQ(a[k].stable, b[k].stable);
    if (a[k].stable) {
      EXPECT_EQ(a[k].cost, b[k].cost) << k;
      EXPECT_EQ(a[k].cost, c[k].cost) << k;
      ++stable;
    } else {
      EXPECT_TRUE(std::isnan(b[k].cost));
      unstable += a[k].valid ? 1U : 0U;
    }
  }
  EXPECT_GT(stable, 8U);
  EXPECT_GT(unstable, 0U);
}

TEST(Lanes, TheDescentWithBatchedProbesIsTheOneSetDescent) {
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  CostSettings cs;
  cs.horizon_s = 30.0;
  DescentSettings ds;
  ds.variables = {Gain::kKD, Gain::kKI, Gain::kAlpha};
  ds.max_iterations = 8;
  const CostFunction one = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  const auto a = steepest_descent(p, one, ds);
  const auto b = steepest_descent(p, batched(CostKind::kTurbulence, cs), ds);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.cost_history, b.cost_history);
  EXPECT_LT(b.cost, b.initial_cost);
}

}  // namespace
}  // namespace als
