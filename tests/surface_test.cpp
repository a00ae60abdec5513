// Cost surfaces: the same numbers on one thread and two, the paper's KI × KD
// grid with its invalid and unstable points marked.

#include "als/analysis/surface.hpp"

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

}  // namespace
}  // namespace als
