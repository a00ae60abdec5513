// Issue 3's surface benchmark: a 101 × 101 grid of 100 s turbulence runs
// (Figure 12's KI × KD axes, with the noise filter), on one thread and two.
//
//   build/release/bench/als_surface_bench --benchmark_min_time=0.01s

#include <benchmark/benchmark.h>

#include "als/analysis/surface.hpp"

namespace {

void BM_Surface101x101(benchmark::State& state) {
  als::ClosedLoop::Params p;
  p.ground.noise_filter_enabled = true;
  als::CostSettings cs;
  cs.horizon_s = 100.0;
  const als::CostFunction j = [&](const als::ClosedLoop::Params& q) { return als::turbulence_cost(q, cs); };
  const als::Axis ki{als::Gain::kKI, 0.0, 15.0, 101}, kd{als::Gain::kKD, 0.0, 15.0, 101};
  std::size_t stable = 0;
  for (auto _ : state) {
    const auto pts = als::cost_surface(p, j, ki, kd, static_cast<unsigned>(state.range(0)));
    stable = 0;
    for (const auto& pt : pts) stable += pt.stable ? 1U : 0U;
    benchmark::DoNotOptimize(stable);
  }
  state.counters["stable_points"] = static_cast<double>(stable);
  state.counters["points_per_s"] =
      benchmark::Counter(101.0 * 101.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_Surface101x101)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
