// als-sim: the plant simulator. It plays one or more aircraft (libals'
// SimulatedAircraft: the AircraftModel, turbulence and radar noise), publishes
// their radar samples and approach plans, and flies the pitch commands that
// als-tracker sends back.
//
//   --mode lockstep: publish sample n, wait for the command that answers it,
//   integrate one Δt, repeat. Deterministic and faster than real time; with
//   the same scenario, seed and config it equals `als-study simulate`.
//
//   export CYCLONEDDS_URI=file://$PWD/deploy/dds/cyclonedds-loopback.xml
//   als-sim --scenario step --duration 60 --csv sim.csv --summary-json sim.json

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "als/analysis/costs.hpp"
#include "als/analysis/step_metrics.hpp"
#include "als/io/csv_writer.hpp"
#include "als/loop/closed_loop.hpp"
#include "als_dds/topics.hpp"
#include "runtime.hpp"
#include "sim_config.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

als::DisturbanceOverride::Mode mode_of(const std::string& s) {
  if (s == "on") return als::DisturbanceOverride::Mode::kOn;
  if (s == "off") return als::DisturbanceOverride::Mode::kOff;
  return als::DisturbanceOverride::Mode::kScenario;
}

// Aircraft k (0-based) flies its own variant of the scenario: its own seed
// (seed + k) and a reference scaled by k + 1, so each has its own target.
als::ScenarioParams for_aircraft(als::ScenarioParams s, std::uint64_t k) {
  const double scale = static_cast<double>(k + 1);
  s.seed += k;
  s.step_height_m *= scale;
  s.sine_amplitude_m *= scale;
  s.ramp_rate_m_s *= scale;
  s.glide_start_m += 10.0 * static_cast<double>(k);
  return s;
}

struct Aircraft {
  std::uint32_t id;
  als::SimulatedAircraft world;
  als::ScenarioParams settings;
  double last_cmd_rad{0.0};
  std::vector<double> altitude;
  std::vector<double> tracking_error;  //!< z(n) − r(n) [m]
  std::vector<std::int64_t> rtt_ns;
  std::uint64_t commands{0}, stale_commands{0}, injected_faults{0};
};

class Simulator {
 public:
  struct Faults {
    std::optional<std::uint64_t> nonfinite_at;  //!< aircraft 1's sample with a NaN altitude
    std::optional<std::uint64_t> pause_after;   //!< stall after this sample ...
    double pause_s{0.0};                        //!< ... for this long (wall clock)
  };

  Simulator(const als::sim::SimConfig& c, Faults faults)
      : c_(c),
        faults_(faults),
        participant_(static_cast<dds_domainid_t>(c.dds.domain_id)),
        topics_(participant_, c.dds.radar_reliable),
        radar_writer_(participant_, topics_.radar,
                      als::dds::with_offered_timing(als::dds::radar_qos(c.dds.radar_reliable), c.loop.loop.ground.dt_s)),
        plan_writer_(participant_, topics_.plan, als::dds::plan_qos()),
        command_reader_(participant_, topics_.command, als::dds::command_qos()),
        commands_ready_(command_reader_),
        waitset_(participant_) {
    waitset_.attach(commands_ready_, 1);
    const auto scenario = als::parse_scenario(c.sim.scenario);
    const als::DisturbanceOverride d{mode_of(c.sim.turbulence), mode_of(c.sim.radar_noise)};
    for (std::uint64_t k = 0; k < c.sim.aircraft; ++k) {
      const auto settings = for_aircraft(c.loop.scenario, k);
      const auto loop = als::make_scenario(scenario, c.loop.loop, settings, d);
      aircraft_.push_back(Aircraft{static_cast<std::uint32_t>(k + 1), als::SimulatedAircraft(loop.world()), settings, 0.0, {}, {}, {}, 0, 0, 0});
    }
  }

  // Waits until a tracker reads our samples and plans and writes commands.
  void wait_for_tracker() {
    const std::int64_t give_up = als::runtime::monotonic_ns() + seconds_ns(c_.sim.discovery_timeout_s);
    while (radar_writer_.matched_readers() == 0 || plan_writer_.matched_readers() == 0 ||
           command_reader_.matched_writers() == 0) {
      if (g_stop) throw std::runtime_error("stopped while waiting for a tracker");
      if (als::runtime::monotonic_ns() > give_up)
        throw std::runtime_error("no tracker on DDS domain " + std::to_string(c_.dds.domain_id) + " after " +
                                 std::to_string(c_.sim.discovery_timeout_s) +
                                 " s (is als-tracker running with the same domain and CYCLONEDDS_URI?)");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // Publishes every aircraft's plan and waits until the tracker has it, so
  // sample 0 is answered on the plan (the tracker takes plans first).
  void publish_plans() {
    for (const auto& a : aircraft_) {
      const auto plan = als::runtime::to_wire(a.world.params().reference, a.id, 1, 0);
      als::dds::check(dds_write(plan_writer_.get(), &plan), "write approach plan");
    }
    als::dds::check(dds_wait_for_acks(plan_writer_.get(), seconds_ns(c_.sim.answer_timeout_s)),
                    "wait for the tracker to acknowledge the approach plans");
  }

  void run_lockstep(std::uint64_t samples, als::io::CsvWriter* csv) {
    const double dt = c_.loop.loop.ground.dt_s;
    std::vector<als_wire_PitchCommand> answer(aircraft_.size());
    std::vector<bool> pending(aircraft_.size());
    const std::int64_t started = als::runtime::monotonic_ns();
    std::int64_t next_progress = started + 2'000'000'000;
    for (std::uint64_t n = 0; n < samples && !g_stop; ++n) {
      std::vector<als::SimulatedAircraft::Measurement> m(aircraft_.size());
      for (std::size_t k = 0; k < aircraft_.size(); ++k) {
        auto& a = aircraft_[k];
        m[k] = a.world.measure();                                              // step 1
        als_wire_RadarSample s{};
        s.aircraft_id = a.id;
        s.seq = n;
        s.altitude_m = m[k].measured_m;
        s.range_m = range_m(a, m[k].t_s);
        const bool inject = faults_.nonfinite_at && *faults_.nonfinite_at == n && k == 0;
        if (inject) {
          s.altitude_m = std::nan("");
          ++a.injected_faults;
        }
        pending[k] = !inject;  // the tracker must refuse it: no answer expected
        s.measured_at_ns = als::runtime::monotonic_ns();
        als::dds::check(radar_writer_.write(s), "write radar sample");
      }
      await_answers(n, answer, pending);
      for (std::size_t k = 0; k < aircraft_.size(); ++k) {
        auto& a = aircraft_[k];
        const bool answered = answer[k].answers_seq == n && answer[k].aircraft_id == a.id;
        // A sample the tracker refused has no command: the aircraft holds the last one.
        const double cmd = answered ? answer[k].pitch_cmd_rad : a.last_cmd_rad;
        a.last_cmd_rad = cmd;
        als::ClosedLoop::Sample row;
        row.n = m[k].n;
        row.t_s = m[k].t_s;
        row.reference_m = m[k].reference_m;
        row.altitude_m = m[k].altitude_m;
        row.measured_m = m[k].measured_m;
        row.noise_m = m[k].noise_m;
        row.pitch_cmd_rad = cmd;
        if (answered) {
          row.position_m = answer[k].position_m;
          row.error_m = answer[k].error_m;
          row.ze_m = answer[k].ze_m;
          row.error_rate_m_s = answer[k].error_rate_m_s;
          row.error_acc_m_s2 = answer[k].error_acc_m_s2;
        }
        row.turbulence_rad = a.world.fly(cmd);                                  // step 6
        a.altitude.push_back(row.altitude_m);
        a.tracking_error.push_back(row.altitude_m - row.reference_m);
        if (csv) {
          const double extra[] = {static_cast<double>(a.id),
                                  answered ? static_cast<double>(a.rtt_ns.back()) : std::nan(""),
                                  answered ? static_cast<double>(answer[k].seq) : std::nan("")};
          csv->write(row, extra);
        }
        answer[k] = als_wire_PitchCommand{};
      }
      if (als::runtime::monotonic_ns() > next_progress) {
        std::fprintf(stderr, "als-sim: t = %.1f / %.1f s, %zu aircraft, round trip %s\n", static_cast<double>(n) * dt,
                     static_cast<double>(samples - 1) * dt, aircraft_.size(),
                     als::runtime::percentiles(aircraft_[0].rtt_ns).to_string().c_str());
        next_progress += 2'000'000'000;
      }
      samples_run_ = n + 1;
      if (faults_.pause_after && *faults_.pause_after == n)
        std::this_thread::sleep_for(std::chrono::duration<double>(faults_.pause_s));
    }
    const double wall_s = static_cast<double>(als::runtime::monotonic_ns() - started) * 1e-9;
    std::fprintf(stderr, "als-sim: done, %llu samples of %zu aircraft in %.2f s (%.0fx real time)\n",
                 static_cast<unsigned long long>(samples_run_), aircraft_.size(), wall_s,
                 static_cast<double>(samples_run_) * dt / std::max(wall_s, 1e-9));
  }

  // Retires every radar instance, as a radar does when a track ends.
  void retire() {
    for (const auto& a : aircraft_) {
      als_wire_RadarSample s{};
      s.aircraft_id = a.id;
      s.seq = samples_run_;
      radar_writer_.writedispose(s);
    }
    dds_wait_for_acks(radar_writer_.get(), seconds_ns(1.0));
  }

  nlohmann::json summary() const {
    nlohmann::json j;
    const double dt = c_.loop.loop.ground.dt_s;
    j["mode"] = c_.sim.mode;
    j["scenario"] = c_.sim.scenario;
    j["samples"] = samples_run_;
    j["stopped_early"] = g_stop.load();
    for (const auto& a : aircraft_) {
      nlohmann::json x;
      x["aircraft_id"] = a.id;
      x["commands"] = a.commands;
      x["stale_commands"] = a.stale_commands;
      x["injected_nonfinite"] = a.injected_faults;
      x["missing_commands"] = samples_run_ - a.commands - a.injected_faults;
      x["round_trip"] = als::runtime::percentiles(a.rtt_ns).to_json();
      x["final_altitude_m"] = a.altitude.empty() ? 0.0 : a.altitude.back();
      x["final_reference_m"] = a.world.params().reference.at(static_cast<double>(samples_run_ - 1) * dt);
      if (c_.sim.scenario == "step" && !a.altitude.empty()) {
        const auto m = als::step_metrics(a.altitude, dt, a.settings.step_height_m);
        x["step"] = {{"overshoot_pct", m.overshoot_pct}, {"rise_10_90_s", m.rise_10_90_s},
                     {"settling_5pct_s", m.settling_s}};
      }
      // ∫ (r − z)² dt: eq 12 when r = 0 (turbulence), eq 13 for a unit step.
      x["tracking_cost_m2s"] = als::integral_square_error(a.tracking_error, dt, 0.0);
      j["aircraft"].push_back(x);
    }
    return j;
  }

 private:
  static std::int64_t seconds_ns(double s) { return static_cast<std::int64_t>(s * 1e9); }

  double range_m(const Aircraft& a, double t_s) const {
    const auto& r = a.world.params().reference;
    const bool glide = r.kind == als::Reference::Kind::kRamp && r.ramp_clamped && r.ramp_rate_m_s < 0.0;
    if (!glide) return c_.sim.range_m;
    const double to_go_s = r.start_time_s + (r.start_m - r.ramp_end_m) / -r.ramp_rate_m_s - t_s;
    return c_.sim.approach_speed_m_s * std::max(0.0, to_go_s);
  }

  void await_answers(std::uint64_t n, std::vector<als_wire_PitchCommand>& answer, std::vector<bool>& pending) {
    const std::int64_t give_up = als::runtime::monotonic_ns() + seconds_ns(c_.sim.answer_timeout_s);
    std::array<als_wire_PitchCommand, 16> cmds{};
    std::array<dds_sample_info_t, 16> infos{};
    std::array<dds_attach_t, 2> triggered{};
    auto open = [&] { return std::any_of(pending.begin(), pending.end(), [](bool p) { return p; }); };
    while (open()) {
      const std::size_t got = command_reader_.take(cmds, infos);
      const std::int64_t now = als::runtime::monotonic_ns();
      for (std::size_t i = 0; i < got; ++i) {
        if (!infos[i].valid_data) continue;
        const auto& c = cmds[i];
        if (c.aircraft_id == 0 || c.aircraft_id > aircraft_.size()) continue;
        const std::size_t k = c.aircraft_id - 1;
        if (pending[k] && c.answers_seq == n) {
          answer[k] = c;
          pending[k] = false;
          aircraft_[k].rtt_ns.push_back(now - c.answers_measured_at_ns);
          ++aircraft_[k].commands;
        } else {
          ++aircraft_[k].stale_commands;  // a coasting tick, or an answer to an earlier sample
        }
      }
      if (got > 0) continue;
      if (g_stop) return;
      if (now > give_up) {
        for (std::size_t k = 0; k < pending.size(); ++k)
          if (pending[k])
            throw std::runtime_error("no command for aircraft " + std::to_string(aircraft_[k].id) + ", radar sample " +
                                     std::to_string(n) + " (t = " + std::to_string(static_cast<double>(n) * c_.loop.loop.ground.dt_s) +
                                     " s) within " + std::to_string(c_.sim.answer_timeout_s) + " s");
      }
      waitset_.wait(std::min<std::int64_t>(give_up - now, 50'000'000), triggered);
    }
  }

  als::sim::SimConfig c_;
  Faults faults_;
  als::dds::Participant participant_;
  als::dds::Topics topics_;
  als::dds::Writer<als_wire_RadarSample> radar_writer_;
  als::dds::Writer<als_wire_ApproachPlan> plan_writer_;
  als::dds::Reader<als_wire_PitchCommand> command_reader_;
  als::dds::ReadCondition commands_ready_;
  als::dds::WaitSet waitset_;
  std::vector<Aircraft> aircraft_;
  std::uint64_t samples_run_{0};
};

void print_summary(const nlohmann::json& s) {
  std::printf("als-sim %s, scenario %s: %llu samples%s\n", s["mode"].get<std::string>().c_str(),
              s["scenario"].get<std::string>().c_str(), static_cast<unsigned long long>(s["samples"].get<std::uint64_t>()),
              s["stopped_early"].get<bool>() ? " (stopped early)" : "");
  for (const auto& a : s["aircraft"]) {
    const auto& r = a["round_trip"];
    std::printf("  aircraft %u: commands %llu, missing %llu, final altitude %.4f m (reference %.4f m), cost int (r-z)^2 dt %.4f m^2 s\n",
                a["aircraft_id"].get<unsigned>(), static_cast<unsigned long long>(a["commands"].get<std::uint64_t>()),
                static_cast<unsigned long long>(a["missing_commands"].get<std::uint64_t>()),
                a["final_altitude_m"].get<double>(), a["final_reference_m"].get<double>(), a["tracking_cost_m2s"].get<double>());
    std::printf("    round trip: p50 %.1f us, p90 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n",
                r["p50_ns"].get<double>() / 1e3, r["p90_ns"].get<double>() / 1e3, r["p99_ns"].get<double>() / 1e3,
                r["p99_9_ns"].get<double>() / 1e3, r["max_ns"].get<double>() / 1e3);
    if (a.contains("step"))
      std::printf("    step: overshoot %.1f %%, rise 10-90 %% %.2f s, settling %.2f s\n",
                  a["step"]["overshoot_pct"].get<double>(), a["step"]["rise_10_90_s"].get<double>(),
                  a["step"]["settling_5pct_s"].get<double>());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"als-sim: plant simulator for als-tracker (aircraft, turbulence, radar noise over DDS)"};
  std::optional<std::string> config_path;
  std::vector<std::string> overrides;
  std::optional<std::string> mode, scenario, csv_path, summary_path;
  std::optional<double> duration;
  std::optional<std::uint64_t> seed, aircraft;
  Simulator::Faults faults;
  bool noise_filter = false;
  app.add_option("--config", config_path, "TOML configuration file")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override one parameter: section.key=value (repeatable)")->allow_extra_args(false);
  app.add_option("--mode", mode, "lockstep (default)");
  app.add_option("--scenario", scenario, "step, turbulence, sine, ramp or glide (default: step)");
  app.add_option("--duration", duration, "simulated time [s] (default: scenario.duration_s)");
  app.add_option("--seed", seed, "master seed; aircraft k uses seed + k");
  app.add_option("--aircraft", aircraft, "number of aircraft, ids 1..N");
  app.add_flag("--noise-filter", noise_filter, "tell the summary the tracker runs the noise-rejection filter");
  app.add_option("--csv", csv_path, "write every sample of every aircraft (als-study's columns + timing)");
  app.add_option("--summary-json", summary_path, "write the summary as JSON");
  app.add_option("--inject-nonfinite-at", faults.nonfinite_at, "send aircraft 1's sample SEQ with a NaN altitude");
  app.add_option("--pause-after", faults.pause_after, "stall after sample SEQ (a radar that hiccups)");
  app.add_option("--pause-s", faults.pause_s, "how long the stall lasts [s]")->check(CLI::Range(0.0, 60.0));
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    std::vector<std::string> all = overrides;
    if (mode) all.push_back("sim.mode=" + *mode);
    if (scenario) all.push_back("sim.scenario=" + *scenario);
    if (duration) all.push_back("scenario.duration_s=" + std::to_string(*duration));
    if (seed) all.push_back("scenario.seed=" + std::to_string(*seed));
    if (aircraft) all.push_back("sim.aircraft=" + std::to_string(*aircraft));
    if (noise_filter) all.push_back("noise_filter.enabled=true");
    als::sim::SimConfig c;
    c.loop.explicitly_set = als::load_settings(als::sim::sim_parameter_table(), c, config_path, all);
    c.finalize();

    Simulator sim(c, faults);
    std::optional<als::io::CsvWriter> csv;
    if (csv_path) csv.emplace(*csv_path, std::vector<std::string>{"aircraft_id", "round_trip_ns", "command_seq"});
    std::fprintf(stderr, "als-sim: waiting for a tracker on DDS domain %llu\n",
                 static_cast<unsigned long long>(c.dds.domain_id));
    sim.wait_for_tracker();
    sim.publish_plans();
    const auto samples = static_cast<std::uint64_t>(std::llround(c.loop.scenario.duration_s / c.loop.loop.ground.dt_s)) + 1;
    sim.run_lockstep(samples, csv ? &*csv : nullptr);
    sim.retire();
    if (csv) csv->close();
    const auto s = sim.summary();
    if (summary_path) als::runtime::write_text_file(*summary_path, s.dump(2) + "\n");
    print_summary(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-sim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
