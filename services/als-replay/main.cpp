// als-replay: plays a recording's radar samples and plans into a tracker
// and compares the tracker's commands with the recorded ones
// (als/replayer/replayer.hpp says how).

#include <atomic>
#include <csignal>
#include <cstdio>

#include "als/cli/cli.hpp"
#include "als/replayer/replayer.hpp"
#include "als/runtime/logging.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

using namespace als;
using als::replayer::Options;


int main(int argc, char** argv) {
  CLI::App app{"als-replay: play a recording's radar samples and plans into a tracker and compare its commands",
               "als-replay"};
  cli::add_version(app, "als-replay");
  Options o;
  app.add_option("recording", o.recording, "the .mcap recording (als-record)")->required()->check(CLI::ExistingFile);
  app.add_option("--domain", o.domain, "DDS domain id of the tracker")->check(CLI::Range(0, 230));
  app.add_option("--speed", o.speed, "play at the recorded timing, this many times faster (0: lockstep)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--aircraft", o.aircraft, "only these aircraft ids (default: all)");
  app.add_option("--dt", o.dt_s, "the radar period for the costs [s]")->check(CLI::Range(1e-4, 10.0));
  app.add_option("--answer-timeout", o.answer_timeout_s,
                 "lockstep: the longest wait for a sample's answer before the next sample [s]")
      ->check(CLI::Range(0.001, 60.0));
  app.add_option("--discovery-timeout", o.discovery_timeout_s, "the longest wait for a tracker [s]")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--plan-timeout", o.plan_timeout_s, "the longest wait for the tracker to apply a plan [s]")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--report-json", o.report_json, "write the per-aircraft report here");
  app.add_option("--commands-csv", o.commands_csv, "write the tracker's commands here (full precision)");
  app.add_flag("--require-identical", o.require_identical, "exit 3 unless every command equals the recording");
  app.add_flag("--tracker", o.own_tracker, "start an als-tracker of its own for the replay (and stop it after)");
  app.add_option("--set", o.tracker_sets, "a setting of that tracker, section.key=value (repeatable; implies --tracker)")
      ->allow_extra_args(false);
  app.add_option("--tracker-config", o.tracker_config, "that tracker's TOML (implies --tracker)")
      ->check(CLI::ExistingFile);
  app.add_option("--tracker-exe", o.tracker_exe, "the als-tracker to start (default: beside this program, or PATH)");
  cli::add_security_options(app, o.security, "simulator");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  o.own_tracker = o.own_tracker || !o.tracker_sets.empty() || o.tracker_config.has_value();
  runtime::setup_logging("als-replay");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return replayer::run_replay(o, g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-replay: error: %s\n", e.what());
    return 1;
  }
}
