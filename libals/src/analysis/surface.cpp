#include "als/analysis/surface.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "als/blocks/parameter_error.hpp"

namespace als {

std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, CostKind kind, const CostSettings& settings,
                                       const Axis& x, const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  // The points reach the cost after is_stable: no second check.
  return cost_surface(base, batched(kind, settings, true), x, y, threads, progress);
}

std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, const BatchCostFunction& cost, const Axis& x,
                                       const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<SurfacePoint> out(x.points * y.points);
  const std::size_t groups = (out.size() + kBatchLanes - 1) / kBatchLanes;
  // Groups of points are independent: each worker takes the next group until
  // none is left. The cost function must be safe to call concurrently (the
  // library's are: every evaluation builds its own loops).
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  auto worker = [&](bool reports) {
    std::vector<ClosedLoop::Params> sets;
    std::vector<std::size_t> index;
    std::vector<double> costs;
    for (std::size_t g = next++; g < groups; g = next++) {
      sets.clear();
      index.clear();
      const std::size_t end = std::min(out.size(), (g + 1) * kBatchLanes);
      for (std::size_t k = g * kBatchLanes; k < end; ++k) {
        const std::size_t i = k % x.points, j = k / x.points;
        ClosedLoop::Params p = base;
        gain_ref(p, x.gain) = x.at(i);
        gain_ref(p, y.gain) = y.at(j);
        SurfacePoint s{x.at(i), y.at(j), true, false, std::numeric_limits<double>::quiet_NaN()};
        try {
          p.validate();
        } catch (const ParameterError&) {
          s.valid = false;
        }
        if (s.valid && is_stable(p)) {
          s.stable = true;
          sets.push_back(p);
          index.push_back(k);
        }
        out[k] = s;
      }
      costs.assign(sets.size(), 0.0);
      if (!sets.empty()) cost(sets, costs);
      for (std::size_t m = 0; m < sets.size(); ++m) out[index[m]].cost = costs[m];
      const std::size_t d = done += end - g * kBatchLanes;
      if (reports && progress) progress(d, out.size());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1U, threads); ++t) pool.emplace_back(worker, false);
  worker(true);
  for (auto& t : pool) t.join();
  return out;
}

std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, const CostFunction& cost, const Axis& x,
                                       const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  return cost_surface(base, batched(cost), x, y, threads, progress);
}

}  // namespace als
