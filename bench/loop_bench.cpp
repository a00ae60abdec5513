// Steps per second of the closed loop and of GroundController::step.
//
//   build/release/bench/als_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "als/loop/closed_loop.hpp"
#include "als/loop/ground_controller.hpp"

namespace {

void run_loop(benchmark::State& state, bool noise_filter, bool disturbances) {
  als::ClosedLoop::Params base;
  base.ground.noise_filter_enabled = noise_filter;
  const auto mode = disturbances ? als::DisturbanceOverride::Mode::kOn : als::DisturbanceOverride::Mode::kOff;
  als::ClosedLoop loop(als::make_scenario(als::Scenario::kStep, base, als::ScenarioParams{}, {mode, mode}));
  for (auto _ : state) {
    auto s = loop.step();
    benchmark::DoNotOptimize(s);
    // A bounded run: restart before the sample index makes t large.
    if (loop.sample_index() == 1U << 20U) loop.reset();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_ClosedLoop(benchmark::State& state) { run_loop(state, false, false); }
void BM_ClosedLoopNoiseFilter(benchmark::State& state) { run_loop(state, true, false); }
void BM_ClosedLoopDisturbed(benchmark::State& state) { run_loop(state, false, true); }
void BM_ClosedLoopNoiseFilterDisturbed(benchmark::State& state) { run_loop(state, true, true); }

void BM_GroundControllerStep(benchmark::State& state) {
  als::GroundController::Params p;
  p.noise_filter_enabled = state.range(0) != 0;
  als::GroundController g(p);
  double x = 0.0;
  for (auto _ : state) {
    const auto c = g.step(x, 1.0);
    benchmark::DoNotOptimize(c);
    x += 1e-6;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

BENCHMARK(BM_ClosedLoop);
BENCHMARK(BM_ClosedLoopNoiseFilter);
BENCHMARK(BM_ClosedLoopDisturbed);
BENCHMARK(BM_ClosedLoopNoiseFilterDisturbed);
BENCHMARK(BM_GroundControllerStep)->Arg(0)->Arg(1)->ArgName("noise_filter");
BENCHMARK_MAIN();
