// The surface benchmark: a 101 × 101 grid of 100 s turbulence runs
// (Figure 12's KI × KD axes, with the noise filter), on one thread and two,
// one loop per point (the scalar ClosedLoop) and kBatchLanes loops per step
// (ClosedLoopT<BatchScalar>, the default of cost_surface).
//
//   build/release/bench/als_surface_bench --benchmark_min_time=0.01s

#include <cmath>

#include <benchmark/benchmark.h>

#include "als/analysis/surface.hpp"

namespace {

void BM_Surface101x101(benchmark::State& state) {
  als::ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  als::CostSettings cs;
  cs.horizon_s = 100.0;
  const bool lanes = state.range(1) != 0;
  const als::CostFunction one = [&](const als::ClosedLoop::Params& q) { return als::turbulence_cost(q, cs); };
  const als::Axis ki{als::Gain::kKI, 0.0, 15.0, 101}, kd{als::Gain::kKD, 0.0, 15.0, 101};
  std::size_t stable = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const auto threads = static_cast<unsigned>(state.range(0));
    const auto pts = lanes ? als::cost_surface(p, als::CostKind::kTurbulence, cs, ki, kd, threads)
                           : als::cost_surface(p, one, ki, kd, threads);
    stable = 0;
    sum = 0.0;
    for (const auto& pt : pts)
      if (pt.stable) {
        ++stable;
        sum += pt.cost;
      }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["stable_points"] = static_cast<double>(stable);
  state.counters["cost_sum_m2s"] = sum;  // the same in every row: the batch changes no bit
  state.counters["points_per_s"] =
      benchmark::Counter(101.0 * 101.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_Surface101x101)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "lanes"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_MAIN();
