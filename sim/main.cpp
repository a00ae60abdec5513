// als-sim: the plant simulator. It plays one or more aircraft (libals'
// SimulatedAircraft: the AircraftModel, turbulence and radar noise), publishes
// their approach plans and radar samples, and flies the pitch commands that
// als-tracker sends back.
//
//   --mode lockstep: publish sample n, wait for the command that answers it,
//   integrate one Δt, repeat. Deterministic and faster than real time; with
//   the same scenario, seed and config it equals `als-study simulate`.
//
//   --mode realtime: the radar publishes at 1/Δt on absolute deadlines; a
//   command takes effect when it arrives (the RK4 interval is split at the
//   arrival instant); the sim never waits for the tracker. Round trips,
//   late and missing commands are measured on the sim's own clock.
//
//   export CYCLONEDDS_URI=file://$PWD/deploy/dds/cyclonedds-loopback.xml
//   als-sim --mode realtime --scenario glide --duration 60 --summary-json sim.json

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "als/analysis/step_metrics.hpp"
#include "als/analysis/costs.hpp"
#include "als/io/csv_writer.hpp"
#include "als/loop/closed_loop.hpp"
#include "als_dds/topics.hpp"
#include "realtime.hpp"
#include "runtime.hpp"
#include "sim_config.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::int64_t seconds_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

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

const char* state_name(int s) {
  switch (s) {
    case als_wire_TRACK_ACQUIRING: return "acquiring";
    case als_wire_TRACK_TRACKING: return "tracking";
    case als_wire_TRACK_COASTING: return "coasting";
    case als_wire_TRACK_LOST: return "lost";
  }
  return "unknown";
}

struct Aircraft {
  Aircraft(std::uint32_t id_, als::SimulatedAircraft world_, als::ScenarioParams settings_, als::RadarFaults faults_)
      : id(id_), world(std::move(world_)), settings(settings_), faults(faults_) {}
  std::uint32_t id{0};
  als::SimulatedAircraft world;
  als::ScenarioParams settings;
  // The sample in flight.
  als::SimulatedAircraft::Measurement m{};
  std::int64_t published_ns{0};        //!< when sample m.n left, sim clock
  bool answered{false};                //!< its answer arrived
  als_wire_PitchCommand answer{};      //!< that answer
  std::int64_t answer_rtt_ns{0};
  // The command being flown.
  double cmd_rad{0.0};
  std::uint64_t cmd_seq{0};            //!< tracker's seq of the command flown (newest wins)
  double flown_s{0.0};                 //!< time of the current interval already integrated [s]
  // Record.
  std::vector<double> altitude{}, tracking_error{};
  std::vector<std::int64_t> rtt_ns{};
  std::uint64_t on_time{0}, late{0}, coasting{0}, lost{0}, stale{0}, injected{0};
  std::uint64_t missing{0};            //!< intervals in which no new command arrived
  bool got_command{false};             //!< a new command arrived in this interval
  std::array<std::uint64_t, 4> by_state{};
  bool left_tracking{false};           //!< a command said anything but tracking after acquisition
  // Faults: what went on the wire, and whether a bad sample was answered.
  als::RadarFaults faults;
  struct Delayed {
    als_wire_RadarSample sample;
    dds_time_t source_timestamp;
    std::int64_t due_ns;               //!< realtime: send at (sim clock)
    std::uint64_t due_slot;            //!< lockstep: send in this slot, after its own sample
  };
  std::vector<Delayed> delayed{};
  std::vector<bool> must_not_use{};    //!< by seq: non-finite or outlier
  std::uint64_t messages_sent{0};      //!< radar samples written, duplicates included
  std::uint64_t nonfinite_messages{0}, outlier_messages{0}, finite_duplicates{0};
  std::uint64_t bad_samples_used{0};   //!< commands answering a must-not-use sample (must stay 0)
  bool faulted{false};                 //!< this interval's sample will not be answered as sent
  std::int64_t last_command_ns{0};
  std::int64_t max_command_gap_ns{0};
  dds_instance_handle_t writer{0};     //!< the tracker writer of the last command
  std::uint64_t writers_seen{0};       //!< tracker writers whose commands arrived (restarts, failovers)
};

struct Faults {
  std::optional<std::uint64_t> nonfinite_at;  //!< aircraft 1's sample with a NaN altitude
  std::optional<std::uint64_t> pause_after;   //!< stall after this sample ...
  double pause_s{0.0};                        //!< ... for this long (wall clock)
};

class Simulator {
 public:
  Simulator(const als::sim::SimConfig& c, Faults faults)
      : c_(c),
        dt_s_(c.loop.loop.ground.dt_s),
        faults_(faults),
        participant_(static_cast<dds_domainid_t>(c.dds.domain_id)),
        topics_(participant_, c.dds.radar_reliable),
        radar_writer_(participant_, topics_.radar,
                      als::dds::with_offered_timing(als::dds::radar_qos(c.dds.radar_reliable), dt_s_,
                                                                c.dds.offered_lease_s)
                          .no_autodispose()),  // a dead radar is not a retired track: retire() disposes explicitly
        plan_writer_(participant_, topics_.plan, als::dds::plan_qos()),
        command_reader_(participant_, topics_.command,
                        als::dds::with_requested_lease(als::dds::command_qos(), c.dds.peer_lease_s, dt_s_)),
        commands_ready_(command_reader_),
        waitset_(participant_) {
    waitset_.attach(commands_ready_, 1);
    const auto scenario = als::parse_scenario(c.sim.scenario);
    const als::DisturbanceOverride d{mode_of(c.sim.turbulence), mode_of(c.sim.radar_noise)};
    for (std::uint64_t k = 0; k < c.sim.aircraft; ++k) {
      const auto settings = for_aircraft(c.loop.scenario, k);
      const auto loop = als::make_scenario(scenario, c.loop.loop, settings, d);
      auto fp = c.faults;
      fp.seed += k;
      aircraft_.push_back(Aircraft(static_cast<std::uint32_t>(k + 1), als::SimulatedAircraft(loop.world()), settings,
                                   als::RadarFaults(fp)));
    }
  }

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

  void run(std::uint64_t samples, als::io::CsvWriter* csv) {
    csv_ = csv;
    samples_planned_ = samples;
    started_ns_ = als::runtime::monotonic_ns();
    if (c_.sim.mode == "realtime") run_realtime(samples);
    else run_lockstep(samples);
    const double wall_s = static_cast<double>(als::runtime::monotonic_ns() - started_ns_) * 1e-9;
    std::fprintf(stderr, "als-sim: done, %llu samples of %zu aircraft in %.2f s (%.1fx real time)\n",
                 static_cast<unsigned long long>(samples_run_), aircraft_.size(), wall_s,
                 static_cast<double>(samples_run_) * dt_s_ / std::max(wall_s, 1e-9));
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
    j["mode"] = c_.sim.mode;
    j["scenario"] = c_.sim.scenario;
    j["dt_s"] = dt_s_;
    j["samples"] = samples_run_;
    j["stopped_early"] = samples_run_ < samples_planned_;
    j["tracker_writers_lost_liveliness"] = trackers_lost_;
    j["tracker_deadline_misses"] = tracker_deadline_misses_;
    if (c_.sim.mode == "realtime") {
      j["publish_lateness"] = als::runtime::percentiles(publish_lateness_ns_).to_json();
      j["sim_overruns"] = sim_overruns_;
    }
    for (const auto& a : aircraft_) {
      nlohmann::json x;
      x["aircraft_id"] = a.id;
      x["commands"] = a.on_time + a.late;
      x["on_time"] = a.on_time;
      x["late_commands"] = a.late;
      x["coasting_commands"] = a.coasting;
      x["stale_commands"] = a.stale;
      x["injected_nonfinite"] = a.injected;
      x["missing_commands"] = a.missing;
      x["lost_commands"] = a.lost;
      x["radar_messages_sent"] = a.messages_sent;
      x["nonfinite_messages"] = a.nonfinite_messages;
      x["outlier_messages"] = a.outlier_messages;
      x["finite_duplicates"] = a.finite_duplicates;
      x["bad_samples_used"] = a.bad_samples_used;
      x["max_command_gap_s"] = static_cast<double>(a.max_command_gap_ns) * 1e-9;
      x["tracker_writers_seen"] = a.writers_seen;
      const auto& f = a.faults.record();
      x["faults"] = {{"samples", f.samples},     {"stopped", f.stopped},       {"bursts", f.bursts},
                     {"burst_dropped", f.burst_dropped}, {"dropped", f.dropped}, {"frozen", f.frozen},
                     {"nonfinite", f.nonfinite}, {"outliers", f.outliers},     {"duplicates", f.duplicates},
                     {"delayed", f.delayed},     {"reordered", f.reordered}};
      x["left_tracking"] = a.left_tracking;
      for (int s = 0; s < 4; ++s) x["commands_by_state"][state_name(s)] = a.by_state[static_cast<std::size_t>(s)];
      x["round_trip"] = als::runtime::percentiles(a.rtt_ns).to_json();
      x["final_altitude_m"] = a.altitude.empty() ? 0.0 : a.altitude.back();
      x["final_reference_m"] = a.world.params().reference.at(static_cast<double>(samples_run_ - 1) * dt_s_);
      if (c_.sim.scenario == "step" && !a.altitude.empty()) {
        const auto m = als::step_metrics(a.altitude, dt_s_, a.settings.step_height_m);
        x["step"] = {{"overshoot_pct", m.overshoot_pct}, {"rise_10_90_s", m.rise_10_90_s},
                     {"settling_5pct_s", m.settling_s}};
      }
      // ∫ (r − z)² dt: eq 12 when r = 0 (turbulence), eq 13 for a unit step.
      x["tracking_cost_m2s"] = als::integral_square_error(a.tracking_error, dt_s_, 0.0);
      j["aircraft"].push_back(x);
    }
    return j;
  }

 private:
  // Sample n of every aircraft: measure (step 1), inject the radar's faults,
  // publish, start the interval.
  void publish_samples(std::uint64_t n, bool realtime) {
    for (std::size_t k = 0; k < aircraft_.size(); ++k) {
      auto& a = aircraft_[k];
      a.m = a.world.measure();
      als_wire_RadarSample s{};
      s.aircraft_id = a.id;
      s.seq = n;
      s.range_m = range_m(a, a.m.t_s);
      auto d = a.faults.decide(a.m.t_s, a.m.measured_m);
      if (faults_.nonfinite_at && *faults_.nonfinite_at == n && k == 0) {
        d.altitude_m = std::nan("");  // the tracker must refuse it; the aircraft flies on
        d.corrupted = d.must_not_be_used = true;
        ++a.injected;
      }
      s.altitude_m = d.altitude_m;
      a.must_not_use.push_back(d.must_not_be_used);
      a.faulted = !d.send || d.corrupted || d.delay_s > 0.0 || d.reorder;
      a.answered = false;
      a.got_command = false;
      a.flown_s = 0.0;
      s.measured_at_ns = als::runtime::monotonic_ns();
      a.published_ns = s.measured_at_ns;
      const dds_time_t stamp = dds_time();
      // Samples held back from earlier slots go out after this slot's own.
      std::vector<Aircraft::Delayed> after;
      if (d.send) {
        const int copies = d.duplicate ? 2 : 1;
        if (d.duplicate && std::isfinite(d.altitude_m)) ++a.finite_duplicates;
        for (int c = 0; c < copies; ++c) {
          if (d.delay_s > 0.0 || d.reorder) {
            const auto slots = d.reorder ? 1 : static_cast<std::uint64_t>(std::ceil(d.delay_s / dt_s_));
            a.delayed.push_back({s, stamp, a.published_ns + (d.reorder ? seconds_ns(dt_s_) : seconds_ns(d.delay_s)),
                                 n + std::max<std::uint64_t>(1, slots)});
          } else {
            send(a, s, stamp);
          }
        }
      }
      if (!realtime) send_due(a, n, 0);
      a.world.begin_interval();
    }
  }

  void send(Aircraft& a, const als_wire_RadarSample& s, dds_time_t stamp) {
    als::dds::check(radar_writer_.write(s, stamp), "write radar sample");
    ++a.messages_sent;
    if (!std::isfinite(s.altitude_m)) ++a.nonfinite_messages;
    else if (a.must_not_use[s.seq]) ++a.outlier_messages;
  }

  // Held-back samples that are due: by slot in lockstep, by time in real time.
  // Returns the next due time [ns] of those left (INT64_MAX: none).
  std::int64_t send_due(Aircraft& a, std::uint64_t slot, std::int64_t now_ns) {
    std::int64_t next = INT64_MAX;
    std::size_t keep = 0;
    for (std::size_t i = 0; i < a.delayed.size(); ++i) {
      const auto& x = a.delayed[i];
      const bool due = now_ns == 0 ? x.due_slot <= slot : x.due_ns <= now_ns;
      if (due) {
        send(a, x.sample, x.source_timestamp);
      } else {
        next = std::min(next, x.due_ns);
        a.delayed[keep++] = x;
      }
    }
    a.delayed.resize(keep);
    return next;
  }

  // Takes every pending command; applies the newest to its aircraft at its
  // arrival instant (real time) or as the answer to the sample (lockstep).
  // A command's seq orders it within one tracker's writer: a new writer (a
  // restarted tracker, or the standby taking ownership) starts a new order.
  std::size_t take_commands(std::uint64_t n, bool realtime) {
    std::array<als_wire_PitchCommand, 16> cmds{};
    std::array<dds_sample_info_t, 16> infos{};
    std::size_t total = 0;
    for (;;) {
      const std::size_t got = command_reader_.take(cmds, infos);
      const std::int64_t now = als::runtime::monotonic_ns();
      for (std::size_t i = 0; i < got; ++i) {
        if (!infos[i].valid_data) continue;
        const auto& c = cmds[i];
        if (c.aircraft_id == 0 || c.aircraft_id > aircraft_.size()) continue;
        auto& a = aircraft_[c.aircraft_id - 1];
        if (infos[i].publication_handle != a.writer) {
          a.writer = infos[i].publication_handle;
          a.cmd_seq = 0;
          ++a.writers_seen;
        }
        const int state = static_cast<int>(c.state);
        if (state >= 0 && state < 4) ++a.by_state[static_cast<std::size_t>(state)];
        if (state != als_wire_TRACK_TRACKING && state != als_wire_TRACK_ACQUIRING) a.left_tracking = true;
        const bool coast = c.state == als_wire_TRACK_COASTING || c.state == als_wire_TRACK_LOST;
        if (c.state == als_wire_TRACK_COASTING) ++a.coasting;
        if (c.state == als_wire_TRACK_LOST) ++a.lost;
        if (!coast && c.answers_seq < a.must_not_use.size() && a.must_not_use[c.answers_seq]) ++a.bad_samples_used;
        const bool newer = c.seq > a.cmd_seq;
        if (newer) {
          if (a.last_command_ns != 0) a.max_command_gap_ns = std::max(a.max_command_gap_ns, now - a.last_command_ns);
          a.last_command_ns = now;
          a.got_command = true;
        }
        if (!coast && c.answers_seq == n && !a.answered && !a.faulted) {
          a.answered = true;
          a.answer = c;
          a.answer_rtt_ns = now - c.answers_measured_at_ns;
          a.rtt_ns.push_back(a.answer_rtt_ns);
          ++a.on_time;
        } else if (!realtime && !a.answered && newer && (a.faulted || coast)) {
          // Lockstep: what the tracker made of a faulted slot is flown, and so
          // is a coasting command (the tracker passed this slot's deadline).
          a.answered = true;
          a.answer = c;
        } else if (!coast && c.answers_seq < n && newer) {
          ++a.late;  // answers an earlier sample, after the next one left
          a.rtt_ns.push_back(now - c.answers_measured_at_ns);
        } else if (!coast) {
          ++a.stale;
        }
        if (realtime && newer) {
          // Fly the old command up to the arrival instant, then the new one.
          const double at_s = std::clamp(static_cast<double>(now - a.published_ns) * 1e-9, a.flown_s, dt_s_);
          a.world.advance(a.cmd_rad, at_s - a.flown_s);
          a.flown_s = at_s;
          a.cmd_rad = c.pitch_cmd_rad;
          a.cmd_seq = c.seq;
        }
      }
      total += got;
      if (got < cmds.size()) break;
    }
    return total;
  }

  // Closes sample n of every aircraft: the rest of the interval (step 6), the record.
  void finish_samples() {
    for (auto& a : aircraft_) {
      if (!a.got_command) ++a.missing;
      a.world.advance(a.cmd_rad, dt_s_ - a.flown_s);
      a.world.end_interval();
      als::ClosedLoop::Sample row;
      row.n = a.m.n;
      row.t_s = a.m.t_s;
      row.reference_m = a.m.reference_m;
      row.altitude_m = a.m.altitude_m;
      row.measured_m = a.m.measured_m;
      row.noise_m = a.m.noise_m;
      row.pitch_cmd_rad = a.cmd_rad;
      row.turbulence_rad = a.world.turbulence();
      if (a.answered) {
        row.position_m = a.answer.position_m;
        row.error_m = a.answer.error_m;
        row.ze_m = a.answer.ze_m;
        row.error_rate_m_s = a.answer.error_rate_m_s;
        row.error_acc_m_s2 = a.answer.error_acc_m_s2;
      }
      a.altitude.push_back(row.altitude_m);
      a.tracking_error.push_back(row.altitude_m - row.reference_m);
      if (csv_) {
        const double extra[] = {static_cast<double>(a.id),
                                a.answered ? static_cast<double>(a.answer_rtt_ns) : std::nan(""),
                                a.answered ? static_cast<double>(a.answer.seq) : std::nan(""),
                                a.answered ? 0.0 : 1.0};
        csv_->write(row, extra);
      }
    }
  }

  void run_lockstep(std::uint64_t samples) {
    std::array<dds_attach_t, 2> triggered{};
    std::int64_t next_progress = started_ns_ + 2'000'000'000;
    for (std::uint64_t n = 0; n < samples && !g_stop; ++n) {
      poll_tracker_liveliness();
      publish_samples(n, false);
      const std::int64_t start = als::runtime::monotonic_ns();
      const std::int64_t give_up = start + seconds_ns(c_.sim.answer_timeout_s);
      // A faulted slot gets no answer, and by default the sim does not wait
      // for one: the last command stays in force, and the tracker coasts the
      // slot when the next sample shows it was skipped (the filters' time is
      // the radar's seq). Waiting (sim.fault_wait_s) for the tracker's
      // real-time deadline instead would let every other aircraft's deadline
      // pass too, which lockstep's pauses must not do.
      const std::int64_t faulted_give_up = start + seconds_ns(c_.sim.fault_wait_s);
      for (;;) {
        take_commands(n, false);
        const std::int64_t now = als::runtime::monotonic_ns();
        const auto open = std::find_if(aircraft_.begin(), aircraft_.end(), [&](const Aircraft& a) {
          return !a.answered && (!a.faulted || now < faulted_give_up);
        });
        if (open == aircraft_.end() || g_stop) break;
        if (now > give_up)
          throw std::runtime_error("no command for aircraft " + std::to_string(open->id) + ", radar sample " +
                                   std::to_string(n) + " (t = " + std::to_string(static_cast<double>(n) * dt_s_) +
                                   " s) within " + std::to_string(c_.sim.answer_timeout_s) + " s");
        waitset_.wait(std::min<std::int64_t>({give_up - now, 50'000'000, std::max<std::int64_t>(faulted_give_up - now, 1'000'000)}), triggered);
      }
      // Lockstep: the answer is δc(n) for the whole interval (model.md, step 6);
      // a refused sample leaves the last command in force.
      for (auto& a : aircraft_)
        if (a.answered) {
          a.cmd_rad = a.answer.pitch_cmd_rad;
          a.cmd_seq = a.answer.seq;
        }
      finish_samples();
      samples_run_ = n + 1;
      if (faults_.pause_after && *faults_.pause_after == n)
        std::this_thread::sleep_for(std::chrono::duration<double>(faults_.pause_s));
      if (als::runtime::monotonic_ns() > next_progress) {
        progress(n);
        next_progress += 2'000'000'000;
      }
    }
  }

  void run_realtime(std::uint64_t samples) {
    const std::int64_t period = seconds_ns(dt_s_);
    const std::int64_t t0 = als::runtime::monotonic_ns() + seconds_ns(c_.sim.start_delay_s);
    std::array<dds_attach_t, 2> triggered{};
    std::int64_t next_progress = t0 + 1'000'000'000;
    for (std::uint64_t n = 0; n < samples && !g_stop; ++n) {
      const std::int64_t deadline = t0 + static_cast<std::int64_t>(n) * period;
      // Until sample n is due: commands for sample n − 1 act as they arrive.
      for (;;) {
        take_commands(n == 0 ? 0 : n - 1, true);
        std::int64_t now = als::runtime::monotonic_ns();
        std::int64_t next_due = INT64_MAX;
        for (auto& a : aircraft_) next_due = std::min(next_due, send_due(a, n, now));
        if (now >= deadline - 200'000 || g_stop) break;  // the last 0.2 ms: sleep, do not poll
        waitset_.wait(std::min(deadline - 200'000, next_due) - now, triggered);
      }
      als::runtime::sleep_until_ns(deadline);
      if (n > 0) {
        finish_samples();
        samples_run_ = n;
      }
      if (g_stop) break;
      const std::int64_t lateness = als::runtime::monotonic_ns() - deadline;
      publish_lateness_ns_.push_back(lateness);
      if (lateness > period) ++sim_overruns_;
      poll_tracker_liveliness();
      publish_samples(n, true);
      if (faults_.pause_after && *faults_.pause_after == n)
        std::this_thread::sleep_for(std::chrono::duration<double>(faults_.pause_s));
      if (als::runtime::monotonic_ns() > next_progress) {
        progress(n);
        next_progress += 1'000'000'000;
      }
    }
    if (!g_stop) {
      // The last interval: fly it out, taking its answers as they come.
      const std::int64_t end = t0 + static_cast<std::int64_t>(samples) * period;
      for (;;) {
        take_commands(samples - 1, true);
        const std::int64_t now = als::runtime::monotonic_ns();
        if (now >= end) break;
        waitset_.wait(end - now, triggered);
      }
      finish_samples();
      samples_run_ = samples;
    }
  }

  // DDS liveliness of the trackers' command writers (dds.peer_lease_s > 0):
  // a tracker that dies stops asserting it, and its writer goes not alive.
  void poll_tracker_liveliness() {
    if (c_.dds.peer_lease_s <= 0.0) return;
    dds_liveliness_changed_status_t st{};
    if (dds_get_liveliness_changed_status(command_reader_.get(), &st) != DDS_RETCODE_OK) return;
    // Polled every period. A writer whose lease expires turns not alive (not
    // alive +1, alive −1; a new writer appearing in the same period cannot
    // hide that); one removed outright only lowers the alive count.
    const std::int32_t expired = std::max(0, st.not_alive_count_change);
    const std::int32_t removed = std::max(0, -st.alive_count_change - expired);
    const auto gone = static_cast<std::uint32_t>(expired + removed);
    if (gone > 0) {
      trackers_lost_ += gone;
      std::fprintf(stderr, "als-sim: %u tracker command writer(s) lost liveliness (alive now %u)\n", gone,
                   st.alive_count);
    }
    trackers_alive_ = st.alive_count;
    dds_requested_deadline_missed_status_t dl{};
    if (dds_get_requested_deadline_missed_status(command_reader_.get(), &dl) == DDS_RETCODE_OK)
      tracker_deadline_misses_ = dl.total_count;
  }

  void progress(std::uint64_t n) const {
    const auto& a = aircraft_.front();
    std::fprintf(stderr, "als-sim: t = %.1f / %.1f s, %zu aircraft, late %llu, round trip %s\n",
                 static_cast<double>(n) * dt_s_, static_cast<double>(samples_planned_ - 1) * dt_s_, aircraft_.size(),
                 static_cast<unsigned long long>(a.late), als::runtime::percentiles(a.rtt_ns).to_string().c_str());
  }

  double range_m(const Aircraft& a, double t_s) const {
    const auto& r = a.world.params().reference;
    const bool glide = r.kind == als::Reference::Kind::kRamp && r.ramp_clamped && r.ramp_rate_m_s < 0.0;
    if (!glide) return c_.sim.range_m;
    const double to_go_s = r.start_time_s + (r.start_m - r.ramp_end_m) / -r.ramp_rate_m_s - t_s;
    return c_.sim.approach_speed_m_s * std::max(0.0, to_go_s);
  }

  als::sim::SimConfig c_;
  double dt_s_;
  Faults faults_;
  als::dds::Participant participant_;
  als::dds::Topics topics_;
  als::dds::Writer<als_wire_RadarSample> radar_writer_;
  als::dds::Writer<als_wire_ApproachPlan> plan_writer_;
  als::dds::Reader<als_wire_PitchCommand> command_reader_;
  als::dds::ReadCondition commands_ready_;
  als::dds::WaitSet waitset_;
  std::vector<Aircraft> aircraft_;
  als::io::CsvWriter* csv_{nullptr};
  std::uint64_t samples_run_{0}, samples_planned_{0}, sim_overruns_{0};
  std::uint32_t trackers_alive_{0};
  std::uint64_t trackers_lost_{0};
  std::uint64_t tracker_deadline_misses_{0};  //!< command instances silent past the requested deadline (DDS)
  std::int64_t started_ns_{0};
  std::vector<std::int64_t> publish_lateness_ns_;
};

void print_percentiles(const char* label, const nlohmann::json& r) {
  std::printf("    %s: p50 %.1f us, p90 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us (n = %llu)\n", label,
              r["p50_ns"].get<double>() / 1e3, r["p90_ns"].get<double>() / 1e3, r["p99_ns"].get<double>() / 1e3,
              r["p99_9_ns"].get<double>() / 1e3, r["max_ns"].get<double>() / 1e3,
              static_cast<unsigned long long>(r["count"].get<std::uint64_t>()));
}

void print_summary(const nlohmann::json& s) {
  std::printf("als-sim %s, scenario %s: %llu samples%s\n", s["mode"].get<std::string>().c_str(),
              s["scenario"].get<std::string>().c_str(),
              static_cast<unsigned long long>(s["samples"].get<std::uint64_t>()),
              s["stopped_early"].get<bool>() ? " (stopped early)" : "");
  if (s.contains("publish_lateness")) {
    std::printf("  radar samples: %llu sim overruns\n",
                static_cast<unsigned long long>(s["sim_overruns"].get<std::uint64_t>()));
    print_percentiles("publish lateness", s["publish_lateness"]);
  }
  for (const auto& a : s["aircraft"]) {
    std::printf("  aircraft %u: commands %llu (late %llu, coasting %llu), missing %llu, final altitude %.4f m "
                "(reference %.4f m), cost int (r-z)^2 dt %.4f m^2 s\n",
                a["aircraft_id"].get<unsigned>(), static_cast<unsigned long long>(a["commands"].get<std::uint64_t>()),
                static_cast<unsigned long long>(a["late_commands"].get<std::uint64_t>()),
                static_cast<unsigned long long>(a["coasting_commands"].get<std::uint64_t>()),
                static_cast<unsigned long long>(a["missing_commands"].get<std::uint64_t>()),
                a["final_altitude_m"].get<double>(), a["final_reference_m"].get<double>(),
                a["tracking_cost_m2s"].get<double>());
    print_percentiles("round trip", a["round_trip"]);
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
  bool noise_filter = false;
  bool print_config = false;
  Faults faults;
  app.add_option("--config", config_path, "TOML configuration file")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override one parameter: section.key=value (repeatable)")->allow_extra_args(false);
  app.add_option("--mode", mode, "lockstep (default) or realtime");
  app.add_option("--scenario", scenario, "step, turbulence, sine, ramp or glide (default: step)");
  app.add_option("--duration", duration, "simulated time [s] (default: scenario.duration_s)");
  app.add_option("--seed", seed, "master seed; aircraft k uses seed + k");
  app.add_option("--aircraft", aircraft, "number of aircraft, ids 1..N");
  app.add_flag("--noise-filter", noise_filter, "the tracker runs the noise-rejection filter (for the record)");
  app.add_option("--csv", csv_path, "write every sample of every aircraft (als-study's columns + timing)");
  app.add_option("--summary-json", summary_path, "write the summary and timing figures as JSON");
  app.add_flag("--print-config", print_config, "print the effective configuration as TOML and exit");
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
    if (print_config) {
      std::fputs(als::sim::sim_parameter_table().to_toml(c).c_str(), stdout);
      return 0;
    }

    Simulator sim(c, faults);
    std::optional<als::io::CsvWriter> csv;
    if (csv_path)
      csv.emplace(*csv_path, std::vector<std::string>{"aircraft_id", "round_trip_ns", "command_seq", "late"});
    std::fprintf(stderr, "als-sim: %s, waiting for a tracker on DDS domain %llu\n", c.sim.mode.c_str(),
                 static_cast<unsigned long long>(c.dds.domain_id));
    sim.wait_for_tracker();
    if (c.sim.plans) sim.publish_plans();
    if (c.sim.mode == "realtime")
      for (const auto& w : als::runtime::apply_realtime(c.realtime)) std::fprintf(stderr, "als-sim: warning: %s\n", w.c_str());
    const auto samples = static_cast<std::uint64_t>(std::llround(c.loop.scenario.duration_s / c.loop.loop.ground.dt_s)) + 1;
    sim.run(samples, csv ? &*csv : nullptr);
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
