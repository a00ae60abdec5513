// als-tracker: the ground station's tracker/controller daemon.
//
// Subscribes to als_radar_sample, runs one GroundController per aircraft at
// the radar's rate, publishes als_pitch_command, and als_tracker_status every
// daemon.status_period_s. SIGINT/SIGTERM stop it within one period; SIGHUP
// reloads the config file (log level; controller parameters for new tracks).
//
//   CYCLONEDDS_URI=file://$PWD/deploy/dds/cyclonedds-loopback.xml als-tracker
//   als-tracker --config deploy/config/tracker.toml --set noise_filter.enabled=true

#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <boost/asio.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <pthread.h>
#include <sched.h>

#include "realtime.hpp"
#include "tracker.hpp"

namespace {

using als::tracker::Event;

// At most kBurst messages of one kind per status period; the rest are counted
// and summarised, so a stream of bad samples cannot flood the log.
class ThrottledLog {
 public:
  void log(const Event& e) {
    auto& slot = counts_[static_cast<std::size_t>(e.kind)];
    if (++slot > kBurst) return;
    switch (e.kind) {
      case Event::Kind::kTrackCreated:
        spdlog::info("aircraft {}: track created at {:.2f} m", e.aircraft_id, e.value);
        break;
      case Event::Kind::kTrackDropped:
        spdlog::warn("aircraft {}: track dropped after silence (last seq {})", e.aircraft_id, e.seq);
        break;
      case Event::Kind::kRejected:
        spdlog::warn("aircraft {}: sample {} rejected ({}), altitude {}", e.aircraft_id, e.seq,
                     als::to_string(static_cast<als::SampleFate>(e.detail)), e.value);
        break;
      case Event::Kind::kStateChanged: {
        const auto s = static_cast<als::TrackState>(e.detail);
        const auto level = s == als::TrackState::kTracking ? spdlog::level::info : spdlog::level::warn;
        spdlog::log(level, "aircraft {}: {} at radar slot {} (after {:.3f} s in the previous state)", e.aircraft_id,
                    als::to_string(s), e.seq, e.value);
        break;
      }
      case Event::Kind::kWriteFailed:
        spdlog::error("aircraft {}: writing command {} failed", e.aircraft_id, e.seq);
        break;
      case Event::Kind::kOverrun:
        spdlog::warn("aircraft {}: tick overran the period ({:.1f} us)", e.aircraft_id, e.value / 1e3);
        break;
      case Event::Kind::kTrackRetired:
        spdlog::info("aircraft {}: track retired by the radar (last seq {})", e.aircraft_id, e.seq);
        break;
      case Event::Kind::kPlan:
        spdlog::info("aircraft {}: approach plan revision {}", e.aircraft_id, e.seq);
        break;
    }
  }
  void end_period() {
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (counts_[k] > kBurst) spdlog::warn("{} more log messages of kind {} suppressed", counts_[k] - kBurst, k);
    counts_.fill(0);
  }

 private:
  static constexpr std::uint64_t kBurst = 5;
  std::array<std::uint64_t, Event::kKinds> counts_{};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"als-tracker: ground-station tracker/controller daemon (Roemer 1990 loop over DDS)"};
  std::optional<std::string> config_path;
  std::vector<std::string> overrides;
  bool print_config = false;
  app.add_option("--config", config_path, "TOML configuration file")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override one parameter: section.key=value (repeatable)")->allow_extra_args(false);
  app.add_flag("--print-config", print_config, "print the effective configuration as TOML and exit");
  CLI11_PARSE(app, argc, argv);

  auto logger = spdlog::stderr_logger_mt("als-tracker");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ als-tracker: %v");

  als::tracker::TrackerConfig config;
  try {
    config = als::tracker::load_tracker_config(config_path, overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-tracker: error: %s\n", e.what());
    return 2;
  }
  if (print_config) {
    std::cout << als::tracker::tracker_parameter_table().to_toml(config);
    return 0;
  }
  spdlog::set_level(spdlog::level::from_str(config.daemon.log_level));
  if (!std::getenv("CYCLONEDDS_URI"))
    spdlog::warn("CYCLONEDDS_URI is not set: Cyclone DDS picks its default interface and multicasts discovery "
                 "on it; set it to deploy/dds/cyclonedds-loopback.xml for a single host");

  // Memory locking and SCHED_FIFO before the participant exists, so Cyclone's
  // receive threads (on the data path) inherit the policy; the Asio thread is
  // put back to SCHED_OTHER below; the CPU pin is for the real-time thread only.
  auto rt_process = config.realtime;
  rt_process.cpu = -1;
  for (const auto& w : als::runtime::apply_realtime(rt_process)) spdlog::warn("{}", w);

  try {
    als::dds::Participant participant(static_cast<dds_domainid_t>(config.dds.domain_id));
    als::tracker::Tracker tracker(config, participant);

    boost::asio::io_context io;
    boost::asio::signal_set signals(io, SIGINT, SIGTERM, SIGHUP);
    boost::asio::steady_timer status_timer(io);
    ThrottledLog throttled;
    std::uint32_t deadline_misses_seen = 0;
    const auto status_period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(config.daemon.status_period_s));

    // systemd watchdog: ping at half the interval, and only while the
    // real-time loop's heartbeat moves (a stuck loop gets the daemon restarted).
    std::uint64_t watchdog_us = 0;
    const bool watchdog = sd_watchdog_enabled(0, &watchdog_us) > 0 && watchdog_us > 0;
    boost::asio::steady_timer watchdog_timer(io);
    std::uint64_t last_beat = 0;
    std::function<void(const boost::system::error_code&)> on_watchdog = [&](const boost::system::error_code& ec) {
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

    std::function<void(const boost::system::error_code&, int)> on_signal = [&](const boost::system::error_code& ec,
                                                                                int sig) {
      if (ec) return;
      if (sig == SIGHUP) {
        try {
          auto fresh = als::tracker::load_tracker_config(config_path, overrides);
          spdlog::set_level(spdlog::level::from_str(fresh.daemon.log_level));
          tracker.set_pending_params(fresh.track_params());
          spdlog::info("SIGHUP: configuration reloaded (log level {}; new tracks take the new parameters)",
                       fresh.daemon.log_level);
        } catch (const std::exception& e) {
          spdlog::error("SIGHUP: reload failed, keeping the running configuration: {}", e.what());
        }
        signals.async_wait(on_signal);
        return;
      }
      spdlog::info("signal {}: stopping", sig);
      sd_notify(0, "STOPPING=1");
      tracker.request_stop();
      status_timer.cancel();
      watchdog_timer.cancel();
      signals.cancel();
    };
    signals.async_wait(on_signal);

    std::function<void(const boost::system::error_code&)> on_status = [&](const boost::system::error_code& ec) {
      if (ec) return;
      if (const auto missed = tracker.radar_deadline_misses(); missed > deadline_misses_seen) {
        spdlog::warn("radar silent past its DDS deadline ({} s): {} time(s) so far", 3 * config.loop.loop.ground.dt_s,
                     missed);
        deadline_misses_seen = missed;
      }
      if (const auto peers = tracker.poll_peer_status())
        spdlog::log(peers->first < peers->second ? spdlog::level::warn : spdlog::level::info,
                    "radar writers alive: {} (was {}; DDS liveliness, lease {} s)", peers->first, peers->second,
                    config.dds.peer_lease_s);
      tracker.drain_events([&](const Event& e) { throttled.log(e); });
      throttled.end_period();
      const auto s = tracker.publish_status();
      sd_notifyf(0, "STATUS=%zu aircraft, %llu ticks, %llu overruns, %llu deadline misses", tracker.active_tracks(),
                 static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.overruns),
                 static_cast<unsigned long long>(s.deadline_misses));
      spdlog::debug("status: {} ticks, {} overruns, {} deadline misses, tick compute p50 {} ns p99 {} ns", s.ticks,
                    s.overruns, s.deadline_misses, s.tick_compute_p50_ns, s.tick_compute_p99_ns);
      status_timer.expires_after(status_period);
      status_timer.async_wait(on_status);
    };
    status_timer.expires_after(status_period);
    status_timer.async_wait(on_status);

    std::thread io_thread([&] { io.run(); });
    if (config.realtime.fifo_priority > 0) {
      sched_param normal{};
      pthread_setschedparam(io_thread.native_handle(), SCHED_OTHER, &normal);
    }
    if (config.realtime.cpu >= 0) {
      als::runtime::RealtimeSettings pin;
      pin.cpu = config.realtime.cpu;
      for (const auto& w : als::runtime::apply_realtime(pin)) spdlog::warn("{}", w);
    }
    sd_notifyf(0, "READY=1\nSTATUS=running on DDS domain %llu, dt %g s",
               static_cast<unsigned long long>(config.dds.domain_id), config.loop.loop.ground.dt_s);
    spdlog::info("running on DDS domain {}: Δt {} s, noise filter {}, coasting {}", config.dds.domain_id,
                 config.loop.loop.ground.dt_s, config.loop.loop.ground.noise_filter_enabled ? "on" : "off",
                 config.timing.coast_enabled ? "on" : "off");
    tracker.run();
    io.stop();
    io_thread.join();

    tracker.drain_events([&](const Event& e) { throttled.log(e); });
    throttled.end_period();
    tracker.publish_status();
    const auto t = tracker.totals();
    std::string fates;
    for (std::size_t k = 2; k < als::kSampleFates; ++k)
      fates += (k > 2 ? ", " : "") + std::string(als::to_string(static_cast<als::SampleFate>(k))) + " " +
               std::to_string(t.samples.by_fate[k]);
    spdlog::info(
        "stopped: {} ticks, {} overruns, {} coasting ticks, {} lost ticks; samples received {} = used {} + "
        "superseded {} + rejected {} ({}){}; tracks dropped {}, retired {}; write failures {}, log events lost {}",
        t.ticks, t.overruns, t.deadline_misses, t.lost_ticks, t.samples.received, t.samples.of(als::SampleFate::kUsed),
        t.samples.of(als::SampleFate::kSuperseded), t.samples.rejected(), fates,
        t.samples.balanced() ? "" : " UNBALANCED", t.dropped, t.retired, t.write_failures, t.events_lost);
    const auto compute = tracker.compute_histogram().percentiles();
    const auto age = tracker.age_histogram().percentiles();
    spdlog::info("tick compute: {}", compute.to_string());
    spdlog::info("sample age at tick start: {}", age.to_string());
    if (!config.daemon.timing_json.empty()) {
      auto ledger_json = [](const als::SampleLedger& l) {
        nlohmann::json j = {{"received", l.received}, {"rejected", l.rejected()}, {"balanced", l.balanced()}};
        for (std::size_t k = 0; k < als::kSampleFates; ++k)
          j["by_fate"][std::string(als::to_string(static_cast<als::SampleFate>(k)))] = l.by_fate[k];
        return j;
      };
      nlohmann::json j = {{"ticks", t.ticks},
                          {"overruns", t.overruns},
                          {"deadline_misses", t.deadline_misses},
                          {"lost_ticks", t.lost_ticks},
                          {"tracks_dropped", t.dropped},
                          {"tracks_retired", t.retired},
                          {"samples_received", t.samples.received},
                          {"samples_used", t.samples.of(als::SampleFate::kUsed)},
                          {"samples_rejected", t.samples.rejected()},
                          {"samples", ledger_json(t.samples)},
                          {"tick_compute", compute.to_json()},
                          {"sample_age", age.to_json()}};
      j["aircraft"] = nlohmann::json::array();
      for (const auto& l : tracker.ledgers()) {
        if (!l.in_use.load()) continue;
        auto a = ledger_json(l.snapshot());
        a["aircraft_id"] = l.aircraft_id.load();
        a["commands"] = l.commands.load();
        a["coasted_ticks"] = l.coasted.load();
        a["lost_ticks"] = l.lost_ticks.load();
        a["transitions"] = l.transitions.load();
        a["reacquisitions"] = l.reacquisitions.load();
        j["aircraft"].push_back(a);
      }
      j["unattributed"] = ledger_json(tracker.unattributed().snapshot());
      als::runtime::write_text_file(config.daemon.timing_json, j.dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::shutdown();
  return 0;
}
