#include "als/tracker/daemon.hpp"

#include <fcntl.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <stdexcept>
#include <thread>

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "als/io/text_file.hpp"
#include "als/runtime/realtime.hpp"
#include "als/tracker/dds_tracker.hpp"
#include "als/tracker/event_log.hpp"
#include "als/tracker/operator_endpoints.hpp"

namespace als::tracker {
namespace {

// The signals' self-pipe: the handler writes the signal's number, the io
// loop reads it (catch_signals). Not Asio's signal_set: destroying one puts
// SIG_DFL back while the daemon still tears down its participant.
int signal_pipe[2] = {-1, -1};
void queue_signal(int sig) {
  const int saved = errno;
  const auto byte = static_cast<unsigned char>(sig);
  [[maybe_unused]] const auto n = ::write(signal_pipe[1], &byte, 1);  // a full pipe drops it: one stop is enough
  errno = saved;
}

using Timer = boost::asio::steady_timer;
using ErrorCode = boost::system::error_code;

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

nlohmann::json ledger_json(const SampleLedger& l) {
  nlohmann::json j = {{"received", l.received}, {"rejected", l.rejected()}, {"balanced", l.balanced()}};
  for (std::size_t k = 0; k < kSampleFates; ++k) j["by_fate"][std::string(to_string(static_cast<SampleFate>(k)))] = l.by_fate[k];
  return j;
}

//! The loop stage the commands' sends (stages.send) are part of.
const char* send_stage(const TrackerCore& core) {
  return core.send_timing() == SendTiming::kDeferred ? "write" : "compute";
}

nlohmann::json stages_json(const Tracker& tracker) {
  nlohmann::json j;
  for (std::size_t k = 0; k < LoopStages::kStages; ++k)
    j[std::string(LoopStages::kNames[k])] = tracker.stages().lifetime(static_cast<LoopStages::Stage>(k)).percentiles().to_json();
  j["compute"] = tracker.core().compute_histogram().percentiles().to_json();
  j["send"] = tracker.core().send_histogram().percentiles().to_json();  // each command's DDS write
  const auto spin = tracker.spin_totals();
  j["spin"] = {{"phases", spin.phases}, {"hits", spin.hits}, {"spun_ns", spin.spun_ns}};
  return j;
}

//! One core's totals, timings and every aircraft's ledger.
nlohmann::json core_json(const TrackerCore& core) {
  const auto t = core.totals();
  nlohmann::json j = {{"ticks", t.ticks},
                      {"overruns", t.overruns},
                      {"deadline_misses", t.deadline_misses},
                      {"coasted_ticks", t.coasted_ticks},
                      {"lost_ticks", t.lost_ticks},
                      {"tracks_dropped", t.dropped},
                      {"tracks_retired", t.retired},
                      {"plans_accepted", t.plans_accepted},
                      {"plans_rejected", t.plans_rejected},
                      {"plans_replaced", t.plans_replaced},
                      {"disposes_refused", t.disposes_refused},
                      {"ledgers_reclaimed", t.ledgers_reclaimed},
                      {"radar_writers_gone", t.writers_gone},
                      {"commands_resent", t.commands_resent},
                      {"samples_received", t.samples.received},
                      {"samples_used", t.samples.of(SampleFate::kUsed)},
                      {"samples_rejected", t.samples.rejected()},
                      {"samples", ledger_json(t.samples)},
                      {"tick_compute", core.compute_histogram().percentiles().to_json()},
                      {"sample_age", core.age_histogram().percentiles().to_json()},
                      {"send_within", send_stage(core)}};
  j["aircraft"] = nlohmann::json::array();
  for (const auto& l : core.ledgers()) {
    if (!l.in_use.load()) continue;
    auto a = ledger_json(l.snapshot());
    a["aircraft_id"] = l.aircraft_id.load();
    a["commands"] = l.commands.load();
    a["coasted_ticks"] = l.coasted.load();
    a["lost_ticks"] = l.lost_ticks.load();
    a["transitions"] = l.transitions.load();
    a["reacquisitions"] = l.reacquisitions.load();
    a["last_cmd_rad"] = l.last_cmd_rad.load();
    j["aircraft"].push_back(a);
  }
  j["unattributed"] = ledger_json(core.unattributed().snapshot());
  j["reclaimed"] = ledger_json(core.reclaimed().snapshot());
  return j;
}

void write_timing_json(const Tracker& tracker, const std::string& path) {
  nlohmann::json j = core_json(tracker.core());
  j["plans_undecodable"] = plans_undecodable();
  j["stages"] = stages_json(tracker);
  // The lateral axis's core: its own ticks, ledgers and accounting (its last_cmd_rad a bank).
  if (const auto* lateral = tracker.lateral_core()) j["lateral"] = core_json(*lateral);
  io::write_text_file(path, j.dump(2) + "\n");
}

void log_summary(const Tracker& tracker) {
  const TrackerCore& core = tracker.core();
  const auto t = core.totals();
  std::string fates;
  for (std::size_t k = 2; k < kSampleFates; ++k)
    fates += (k > 2 ? ", " : "") + std::string(to_string(static_cast<SampleFate>(k))) + " " +
             std::to_string(t.samples.by_fate[k]);
  spdlog::info(
      "stopped: {} ticks, {} overruns, {} coasting ticks ({} on a deadline), {} lost ticks; samples received {} = used {} + "
      "superseded {} + rejected {} ({}){}; tracks dropped {}, retired {}; plans accepted {}, rejected {}, "
      "replaced {}, undecodable {}; foreign disposes refused {}; radar writers gone {}; ledgers reclaimed {}; "
      "lockstep answers resent {}; write failures {}, log events lost {}",
      t.ticks, t.overruns, t.coasted_ticks, t.deadline_misses, t.lost_ticks, t.samples.received, t.samples.of(SampleFate::kUsed),
      t.samples.of(SampleFate::kSuperseded), t.samples.rejected(), fates, t.samples.balanced() ? "" : " UNBALANCED",
      t.dropped, t.retired, t.plans_accepted, t.plans_rejected, t.plans_replaced,
      plans_undecodable(), t.disposes_refused,
      t.writers_gone, t.ledgers_reclaimed, t.commands_resent, t.write_failures, t.events_lost);
  if (const auto* lateral = tracker.lateral_core(); lateral && lateral->totals().samples.received > 0) {
    const auto lt = lateral->totals();
    std::string lf;
    for (std::size_t k = 2; k < kSampleFates; ++k)
      if (lt.samples.by_fate[k] > 0)
        lf += (lf.empty() ? "" : ", ") + std::string(to_string(static_cast<SampleFate>(k))) + " " +
              std::to_string(lt.samples.by_fate[k]);
    spdlog::info("lateral axis: {} ticks, {} coasting, {} lost; samples received {} = used {} + superseded {} + "
                 "rejected {}{}{}{}; tracks retired {}, dropped {}",
                 lt.ticks, lt.coasted_ticks, lt.lost_ticks, lt.samples.received, lt.samples.of(SampleFate::kUsed),
                 lt.samples.of(SampleFate::kSuperseded), lt.samples.rejected(), lf.empty() ? "" : " (", lf,
                 lf.empty() ? "" : ")", lt.retired, lt.dropped);
  }
  spdlog::info("tick compute: {}", core.compute_histogram().percentiles().to_string());
  spdlog::info("the commands' sends (DDS write), within the {} stage: {}", send_stage(core),
               core.send_histogram().percentiles().to_string());
  spdlog::info("sample age at tick start: {}", core.age_histogram().percentiles().to_string());
  for (std::size_t k = 0; k < LoopStages::kStages; ++k)
    spdlog::info("loop stage {}: {}", LoopStages::kNames[k],
                 tracker.stages().lifetime(static_cast<LoopStages::Stage>(k)).percentiles().to_string());
  if (const auto spin = tracker.spin_totals(); spin.phases > 0)
    spdlog::info("predictive spin: {} windows, {} with the sample in them, {:.3f} s spun", spin.phases, spin.hits,
                 static_cast<double>(spin.spun_ns) * 1e-9);
}

}  // namespace

void catch_signals() {
  if (signal_pipe[0] < 0 && ::pipe2(signal_pipe, O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::runtime_error(std::string("signal pipe: ") + std::strerror(errno));
  struct sigaction sa {};
  sa.sa_handler = queue_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

int run_daemon(const TrackerConfig& config, const DaemonOptions& options) {
  catch_signals();
  spdlog::set_level(spdlog::level::from_str(config.daemon.log_level));
  if (!std::getenv("CYCLONEDDS_URI"))
    spdlog::warn("CYCLONEDDS_URI is not set: Cyclone DDS picks its default interface and multicasts discovery "
                 "on it; set it to deploy/dds/cyclonedds-loopback.xml for a single host");

  // Memory locking and SCHED_FIFO before the participant exists, so Cyclone's
  // receive threads (on the data path) inherit the policy; the Asio thread is
  // put back to SCHED_OTHER below; the CPU pin is for the real-time thread only.
  for (const auto& w : runtime::apply_realtime_process(config.realtime)) spdlog::warn("{}", w);
  const runtime::CpuLatencyRequest cpu_latency(config.realtime.cpu_latency_us);
  runtime::log_cpu_latency(cpu_latency);

  try {
    dds::Participant participant = runtime::open_participant(config.dds.domain_id, config.security, "als-tracker",
                                                                 config.dds.write_batch);
    Tracker tracker(config, participant);
    TrackerCore& core = tracker.core();

    boost::asio::io_context io;
    std::optional<OperatorEndpoints> endpoints;
    if (config.http.enabled) {
      endpoints.emplace(io, config.http, tracker);
      spdlog::info("serving /metrics, /healthz and /readyz on http://{}:{}", config.http.address, endpoints->port());
    }
    boost::asio::posix::stream_descriptor signals(io, ::dup(signal_pipe[0]));
    unsigned char caught = 0;
    Timer status_timer(io), event_timer(io), watchdog_timer(io);
    EventLog events, lateral_events(" (lateral)");
    // Both axes' events, each throttled on its own.
    const auto drain_events = [&] {
      core.drain_events([&](const Event& e) { events.log(e); });
      if (auto* lateral = tracker.lateral_core()) lateral->drain_events([&](const Event& e) { lateral_events.log(e); });
    };
    const auto end_event_period = [&] {
      events.end_period();
      lateral_events.end_period();
    };
    std::uint32_t deadline_misses_seen = 0;
    // What DDS received on the tracker's input topics and could not decode, logged so far.
    std::array<std::uint64_t, kInputTopics.size()> undecodable_seen{};
    const auto status_period = seconds(config.daemon.status_period_s);
    const auto event_period = seconds(config.loop.params.ground.dt_s);

    // systemd watchdog: ping at half the interval, and only while the
    // real-time loop's heartbeat moves (a stuck loop gets the daemon restarted).
    std::uint64_t watchdog_us = 0;
    const bool watchdog = sd_watchdog_enabled(0, &watchdog_us) > 0 && watchdog_us > 0;
    std::uint64_t last_beat = 0;
    std::function<void(const ErrorCode&)> on_watchdog = [&](const ErrorCode& ec) {
      if (ec) return;
      const auto beat = tracker.heartbeat();
      if (beat != last_beat) sd_notify(0, "WATCHDOG=1");
      last_beat = beat;
      watchdog_timer.expires_after(std::chrono::microseconds(watchdog_us / 2));
      watchdog_timer.async_wait(on_watchdog);
    };
    if (watchdog) {
      watchdog_timer.expires_after(std::chrono::microseconds(watchdog_us / 2));
      watchdog_timer.async_wait(on_watchdog);
    }

    std::function<void(const ErrorCode&, std::size_t)> on_signal;
    const auto wait_signal = [&] { signals.async_read_some(boost::asio::buffer(&caught, 1), on_signal); };
    on_signal = [&](const ErrorCode& ec, std::size_t) {
      if (ec) return;
      const int sig = caught;
      if (sig == SIGHUP) {
        try {
          auto fresh = load_tracker_config(options.config_path, options.overrides);
          // What a reload cannot apply, key by key, from the parameter table.
          for (const auto& key : tracker_parameter_table().restart_keys(config, fresh))
            spdlog::warn("SIGHUP: {} changed: it takes a restart, the running value stays", key);
          spdlog::set_level(spdlog::level::from_str(fresh.daemon.log_level));
          core.set_pending_params(fresh.track_params());
          if (auto* lateral = tracker.lateral_core()) lateral->set_pending_params(fresh.lateral_track_params());
          spdlog::info("SIGHUP: configuration reloaded (log level {}; new tracks take the new parameters)",
                       fresh.daemon.log_level);
        } catch (const std::exception& e) {
          spdlog::error("SIGHUP: reload failed, keeping the running configuration: {}", e.what());
        }
        wait_signal();
        return;
      }
      spdlog::info("signal {}: stopping", sig);
      sd_notify(0, "STOPPING=1");
      tracker.request_stop();
      if (endpoints) endpoints->stop();
      status_timer.cancel();
      event_timer.cancel();
      watchdog_timer.cancel();
      signals.cancel();
    };
    wait_signal();  // a stop or a reload that came while starting is in the pipe already

    // Events reach the log within a period of the real-time thread's making them.
    std::function<void(const ErrorCode&)> on_events = [&](const ErrorCode& ec) {
      if (ec) return;
      drain_events();
      event_timer.expires_after(event_period);
      event_timer.async_wait(on_events);
    };
    event_timer.expires_after(event_period);
    event_timer.async_wait(on_events);

    std::function<void(const ErrorCode&)> on_status = [&](const ErrorCode& ec) {
      if (ec) return;
      if (const auto missed = tracker.radar_deadline_misses(); missed > deadline_misses_seen) {
        spdlog::warn("radar silent past its DDS deadline ({} s): {} time(s) so far", 3 * config.loop.params.ground.dt_s,
                     missed);
        deadline_misses_seen = missed;
      }
      for (std::size_t k = 0; k < kInputTopics.size(); ++k)
        if (const auto u = dds::undecodable(kInputTopics[k].topic); u.count > undecodable_seen[k]) {
          spdlog::warn("{} {} could not be decoded and were dropped by DDS ({} so far on {}; the last: {})",
                       u.count - undecodable_seen[k], kInputTopics[k].what, u.count, kInputTopics[k].topic, u.last);
          undecodable_seen[k] = u.count;
        }
      if (const auto peers = tracker.poll_peer_status())
        spdlog::log(peers->first < peers->second ? spdlog::level::warn : spdlog::level::info,
                    "radar writers alive: {} (was {}; DDS liveliness, lease {} s)", peers->first, peers->second,
                    config.dds.peer_lease_s);
      drain_events();
      end_event_period();
      const auto s = tracker.publish_status();
      sd_notifyf(0, "STATUS=%zu aircraft, %llu ticks, %llu overruns, %llu deadline misses", core.active_tracks(),
                 static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.overruns),
                 static_cast<unsigned long long>(s.deadline_misses));
      spdlog::debug("status: {} ticks, {} overruns, {} deadline misses, tick compute p50 {} ns p99 {} ns", s.ticks,
                    s.overruns, s.deadline_misses, s.tick_compute_p50_ns, s.tick_compute_p99_ns);
      status_timer.expires_after(status_period);
      status_timer.async_wait(on_status);
    };
    status_timer.expires_after(status_period);
    status_timer.async_wait(on_status);

    std::thread io_thread([&] {
      runtime::leave_realtime();
      io.run();
    });
    for (const auto& w : runtime::apply_realtime_pin(config.realtime)) spdlog::warn("{}", w);
    sd_notifyf(0, "READY=1\nSTATUS=running on DDS domain %llu, dt %g s",
               static_cast<unsigned long long>(config.dds.domain_id), config.loop.params.ground.dt_s);
    spdlog::info("running on DDS domain {}: Δt {} s, noise filter {}, coasting {}", config.dds.domain_id,
                 config.loop.params.ground.dt_s, config.loop.params.ground.noise_filter_enabled ? "on" : "off",
                 config.timing.coast_enabled ? "on" : "off");
    if (config.shard.sharded())
      spdlog::info("serving shard {} of {} (partition {}, aircraft by {})", config.shard.index, config.shard.count,
                   config.shard.partition(config.shard.index), config.shard.by);
    tracker.run();
    io.stop();
    io_thread.join();

    drain_events();
    end_event_period();
    tracker.publish_status();
    log_summary(tracker);
    if (!config.daemon.timing_json.empty()) write_timing_json(tracker, config.daemon.timing_json);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::shutdown();
  return 0;
}

}  // namespace als::tracker
