#include "als/analysis/surface.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "als/blocks/parameter_error.hpp"

namespace als {

std::vector<SurfacePoint> cost_surface(const ClosedLoop::Params& base, const CostFunction& cost, const Axis& x,
                                       const Axis& y, unsigned threads,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<SurfacePoint> out(x.points * y.points);
  std::atomic<std::size_t> next{0};
  // Points are independent: each worker takes the next index until none is
  // left. The cost function must be safe to call concurrently (the library's
  // are: every evaluation builds its own loop).
  std::atomic<std::size_t> done{0};
  auto worker = [&](bool reports) {
    for (std::size_t k = next++; k < out.size(); k = next++) {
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
        s.cost = cost(p);
      }
      out[k] = s;
      const std::size_t d = ++done;
      if (reports && progress) progress(d, out.size());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1U, threads); ++t) pool.emplace_back(worker, false);
  worker(true);
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace als
