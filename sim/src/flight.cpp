#include "als/sim/flight.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <spdlog/spdlog.h>

#include "als/io/approach_csv.hpp"
#include "als/io/text_file.hpp"
#include "als/runtime/realtime.hpp"
#include "als/sim/metrics_endpoint.hpp"
#include "als/sim/simulator.hpp"

namespace als::sim {

void fly(const SimConfig& c, const FlightRequest& request, const ProcessFaults& faults, const std::atomic<bool>& stop) {
  const std::uint64_t total = request.runs ? *request.runs : c.sim.aircraft;
  std::vector<ApproachOutcome> outcomes;
  std::vector<ApproachRun> draws;
  nlohmann::json waves = nlohmann::json::array();
  // Before the participant exists: Cyclone's receive threads inherit SCHED_FIFO.
  if (c.mode == Mode::kRealtime)
    for (const auto& w : runtime::apply_realtime_process(c.realtime)) spdlog::warn("{}", w);
  const runtime::CpuLatencyRequest cpu_latency(c.mode == Mode::kRealtime ? c.realtime.cpu_latency_us : -1);
  runtime::log_cpu_latency(cpu_latency);
  for (std::uint64_t first = 0; first < total && !stop; first += c.sim.aircraft) {
    auto wc = c;
    if (request.runs) {
      wc.sim.first_run = first;
      wc.sim.aircraft = std::min<std::uint64_t>(c.sim.aircraft, total - first);
      if (total > c.sim.aircraft) spdlog::info("approaches {}..{} of {}", first, first + wc.sim.aircraft - 1, total);
    }
    Simulator sim(wc, faults, stop);
    std::optional<MetricsEndpoint> metrics;
    if (wc.http.enabled) {
      metrics.emplace(wc.http, sim.metrics());
      spdlog::info("serving /metrics on http://{}:{}", wc.http.address, metrics->port());
    }
    std::optional<io::CsvWriter> csv;
    if (request.csv) csv.emplace(*request.csv, std::vector<std::string>{"aircraft_id", "round_trip_ns", "command_seq", "late"});
    sim.connect();
    if (wc.mode == Mode::kRealtime)
      for (const auto& w : runtime::apply_realtime_pin(wc.realtime)) spdlog::warn("{}", w);
    const double duration_s = wc.scenario_is_approach ? wc.approach.max_duration_s : wc.loop.scenario.duration_s;
    const auto samples = static_cast<std::uint64_t>(std::llround(duration_s / wc.loop.params.ground.dt_s)) + 1;
    sim.run(samples, csv ? &*csv : nullptr);
    sim.retire();
    if (csv) csv->close();
    const auto s = sim.summary();
    for (const auto& a : s.aircraft)
      if (a.approach) {
        outcomes.push_back(*a.approach);
        draws.push_back(a.run);
      }
    waves.push_back(s.to_json());
    if (request.summary != "-") s.print();
  }
  if (request.runs_csv) io::write_text_file(*request.runs_csv, io::approach_runs_csv(outcomes, draws));
  if (request.summary)
    io::write_text_file(*request.summary,
                        (waves.size() == 1 ? waves[0] : nlohmann::json{{"waves", waves}}).dump(2) + "\n");
}

}  // namespace als::sim
