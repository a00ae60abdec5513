// Cost surfaces: the same numbers on one thread and two, the paper's KI × KD
// grid with its invalid and unstable points marked.

#include "als/analysis/surface.hpp"
#include "als/analysis/steepest_descent.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace als {
namespace {

TEST(CostSurface, OneThreadAndTwoAgreeAndEdgesAreMarked) {
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  CostSettings cs;
  cs.horizon_s = 30.0;
  const CostFunction j = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  // Figure 12's axes, coarsely: KI and KD from 0 to 15 s.
  const Axis ki{Gain::kKI, 0.0, 15.0, 6}, kd{Gain::kKD, 0.0, 15.0, 6};
  const auto one = cost_surface(p, j, ki, kd, 1);
  const auto two = cost_surface(p, j, ki, kd, 2);
  ASSERT_EQ(one.size(), 36U);
  std::size_t valid_stable = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].valid, two[k].valid);
    EXPECT_EQ(one[k].stable, two[k].stable);
    if (one[k].stable) {
      EXPECT_EQ(one[k].cost, two[k].cost);  // bit for bit: each point is its own loop
      ++valid_stable;
    } else {
      EXPECT_TRUE(std::isnan(one[k].cost));
    }
  }
  // KI = 0 divides K0 in eq 7: the whole first column is refused, not costed.
  for (std::size_t jj = 0; jj < 6; ++jj) EXPECT_FALSE(one[jj * 6].valid);
  EXPECT_GT(valid_stable, 10U);
  // The original gains' neighbourhood (KI 15, KD 0..3) is stable.
  EXPECT_TRUE(one[5].stable || one[5 + 6].stable);
}

TEST(CostSurface, ItsMinimumIsWhereTheDescentEnds) {
  // The smooth case: Figure 12's J_turb with the filter. The descent from the
  // original gains (KD 1, KI 15) and a grid round the basin it reaches must
  // find the same minimum: the grid's best point is within one grid step of
  // the descent's end, and no grid point is lower than the descent's cost by
  // more than the grid's own resolution allows.
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  CostSettings cs;
  cs.horizon_s = 30.0;
  const CostFunction j = [&](const ClosedLoop::Params& q) { return turbulence_cost(q, cs); };
  DescentSettings ds;
  ds.max_iterations = 500;
  const auto d = steepest_descent(p, j, ds);
  ASSERT_EQ(d.values.size(), 2U);
  const double kd = d.values[0], ki = d.values[1];
  const Axis ki_axis{Gain::kKI, 0.5 * ki, 1.5 * ki, 21}, kd_axis{Gain::kKD, 0.5 * kd, 1.5 * kd, 21};
  const auto grid = cost_surface(p, j, ki_axis, kd_axis, 2);
  const SurfacePoint* best = nullptr;
  for (const auto& pt : grid)
    if (pt.stable && (best == nullptr || pt.cost < best->cost)) best = &pt;
  ASSERT_NE(best, nullptr);
  const double ki_step = ki / 20.0, kd_step = kd / 20.0;
  EXPECT_LE(std::abs(best->x - ki), ki_step * 1.01) << "grid minimum at KI " << best->x << ", descent " << ki;
  EXPECT_LE(std::abs(best->y - kd), kd_step * 1.01) << "grid minimum at KD " << best->y << ", descent " << kd;
  EXPECT_LE(d.cost, best->cost * (1.0 + 1e-3)) << d.stop_reason;
  // The minimum is interior: not on the grid's edge.
  EXPECT_GT(best->x, ki_axis.lo);
  EXPECT_LT(best->x, ki_axis.hi);
  EXPECT_GT(best->y, kd_axis.lo);
  EXPECT_LT(best->y, kd_axis.hi);
}

}  // namespace
}  // namespace als
