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

#include "tracker.hpp"

namespace {

using als::tracker::Event;
using als::tracker::Rejection;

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
                     als::tracker::to_string(static_cast<Rejection>(e.detail)), e.value);
        break;
      case Event::Kind::kCoasted:
        spdlog::warn("aircraft {}: sample {} late, coasting", e.aircraft_id, e.seq);
        break;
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
  std::array<std::uint64_t, 8> counts_{};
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

  try {
    als::dds::Participant participant(static_cast<dds_domainid_t>(config.dds.domain_id));
    als::tracker::Tracker tracker(config, participant);

    boost::asio::io_context io;
    boost::asio::signal_set signals(io, SIGINT, SIGTERM, SIGHUP);
    boost::asio::steady_timer status_timer(io);
    ThrottledLog throttled;
    const auto status_period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(config.daemon.status_period_s));

    std::function<void(const boost::system::error_code&, int)> on_signal = [&](const boost::system::error_code& ec,
                                                                                int sig) {
      if (ec) return;
      if (sig == SIGHUP) {
        try {
          auto fresh = als::tracker::load_tracker_config(config_path, overrides);
          spdlog::set_level(spdlog::level::from_str(fresh.daemon.log_level));
          tracker.set_pending_params(fresh.loop.loop.ground);
          spdlog::info("SIGHUP: configuration reloaded (log level {}; new tracks take the new parameters)",
                       fresh.daemon.log_level);
        } catch (const std::exception& e) {
          spdlog::error("SIGHUP: reload failed, keeping the running configuration: {}", e.what());
        }
        signals.async_wait(on_signal);
        return;
      }
      spdlog::info("signal {}: stopping", sig);
      tracker.request_stop();
      status_timer.cancel();
      signals.cancel();
    };
    signals.async_wait(on_signal);

    std::function<void(const boost::system::error_code&)> on_status = [&](const boost::system::error_code& ec) {
      if (ec) return;
      tracker.drain_events([&](const Event& e) { throttled.log(e); });
      throttled.end_period();
      const auto s = tracker.publish_status();
      spdlog::debug("status: {} ticks, {} overruns, {} deadline misses, tick compute p50 {} ns p99 {} ns", s.ticks,
                    s.overruns, s.deadline_misses, s.tick_compute_p50_ns, s.tick_compute_p99_ns);
      status_timer.expires_after(status_period);
      status_timer.async_wait(on_status);
    };
    status_timer.expires_after(status_period);
    status_timer.async_wait(on_status);

    std::thread io_thread([&] { io.run(); });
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
    spdlog::info(
        "stopped: {} ticks, {} overruns, {} deadline misses; samples received {} = used {} + rejected {} "
        "(non-finite {}, out-of-range {}, old-sequence {}, table-full {}); tracks dropped {}, retired {}; "
        "write failures {}",
        t.ticks, t.overruns, t.deadline_misses, t.received, t.used, t.rejected, t.rejected_by[0], t.rejected_by[1],
        t.rejected_by[2], t.rejected_by[3], t.dropped, t.retired, t.write_failures);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::shutdown();
  return 0;
}
