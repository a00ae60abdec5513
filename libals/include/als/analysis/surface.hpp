#pragma once
// A cost over a 2-D grid of two parameters (Figures 12–13: KI × KD in 0–15,
// α 0.10–1.50 × β 0.01–0.15), computed on several threads. A point whose loop
// is unstable, or whose parameters the blocks refuse (KI = 0 divides K0 in
// eq 7), is marked as such and carries no cost: it is never a huge number
// that a plot would draw as a wall.

#include <cstddef>
#include <functional>
#include <vector>

#include "als/analysis/cost_functions.hpp"

namespace als {

struct Axis {
  Gain gain;
  double lo, hi;
  std::size_t points;
  double at(std::size_t i) const noexcept {
    return points == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(points - 1);
  }
};

struct SurfacePoint {
  double x, y;
  bool valid;   //!< the blocks accept the parameters
  bool stable;  //!< all poles inside the unit circle
  double cost;  //!< NaN unless valid and stable
};

//! Row-major: point (i, j) at index j * x.points + i. threads ≥ 1.
//! progress(done, total), when given, is called from the calling thread only.
//! The library's costs, kBatchLanes stable points per loop step
//! (batch_costs, each point equal bit for bit to cost_of).
std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, CostKind kind, const CostSettings& settings,
                                       const Axis& x, const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {});
//! Any cost, given the stable points kBatchLanes at a time.
std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, const BatchCostFunction& cost, const Axis& x,
                                       const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {});
//! Any one-set cost, called once per stable point.
std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, const CostFunction& cost, const Axis& x,
                                       const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace als
