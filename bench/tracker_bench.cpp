// The tracker's tick, one axis against both: 1000 aircraft, each radar slot
// every aircraft's radar sample through the pitch axis's core and (axes 2)
// its lateral sample through the lateral axis's, commands into a sink that
// keeps nothing. No DDS: the cores' own cost (the checks, the filters, the
// law, the ledger), per aircraft and slot.
//
//   build/release/bench/als_tracker_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "als/tracker/core.hpp"
#include "als/tracker/core_config.hpp"

namespace {

using als::tracker::Clock;
using als::tracker::Command;
using als::tracker::CommandSink;

class BenchClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override { return now; }
  std::int64_t now{1'000'000'000};
};

class NullSink final : public CommandSink {
 public:
  bool send(const Command& c) noexcept override {
    benchmark::DoNotOptimize(c.pitch_cmd_rad);
    return true;
  }
  bool send_final(const Command& c) noexcept override { return send(c); }
};

constexpr std::uint32_t kAircraft = 1000;
constexpr std::int64_t kPeriodNs = 50'000'000;

void BM_TrackerSlot(benchmark::State& state) {
  const bool both = state.range(0) == 2;
  als::tracker::CoreConfig config;
  config.timing.coast_enabled = false;
  config.finalize();
  BenchClock clock;
  NullSink sink;
  als::tracker::TrackerCore pitch(config.core_settings(), sink, clock);
  als::tracker::TrackerCore lateral(config.lateral_core_settings(), sink, clock);
  for (std::uint32_t id = 1; id <= kAircraft; ++id) {
    als::tracker::PlanInput plan;
    plan.aircraft_id = id;
    plan.revision = 1;
    plan.reference.start_m = 100.0;
    pitch.on_plan(plan);
    lateral.on_plan(als::tracker::lateral_plan_of(plan));
  }
  std::uint64_t seq = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(seq) * 0.05;
    for (std::uint32_t id = 1; id <= kAircraft; ++id) {
      const double wobble = std::sin(0.7 * t + id);
      pitch.on_sample({id, seq, static_cast<std::int64_t>(seq), 100.0 + 0.1 * wobble, 4000.0, 1'000'000, 1},
                      clock.now);
      if (both)
        lateral.on_sample({id, seq, static_cast<std::int64_t>(seq), 2.0 * wobble, 4000.0, 1'000'000, 1}, clock.now);
    }
    ++seq;
    clock.now += kPeriodNs;
    // Keep the timing queues from filling (the status thread's job).
    if (seq % 16 == 0) {
      benchmark::DoNotOptimize(pitch.drain_timing());
      benchmark::DoNotOptimize(lateral.drain_timing());
      pitch.drain_events([](const als::tracker::Event&) {});
      lateral.drain_events([](const als::tracker::Event&) {});
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kAircraft);
  state.counters["aircraft"] = kAircraft;
  // Every sample used (none refused: the figure is the used path's).
  const auto used = [](const als::tracker::TrackerCore& c) {
    const auto t = c.totals();
    return t.samples.received == 0 ? 1.0
                                   : static_cast<double>(t.samples.of(als::SampleFate::kUsed)) /
                                         static_cast<double>(t.samples.received);
  };
  state.counters["used"] = both ? std::min(used(pitch), used(lateral)) : used(pitch);
}

}  // namespace

BENCHMARK(BM_TrackerSlot)->Arg(1)->Arg(2)->ArgName("axes")->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
