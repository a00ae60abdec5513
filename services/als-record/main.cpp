// als-record: records every als topic into MCAP, and reads recordings back
// (als/recorder/recorder.hpp says how).

#include <atomic>
#include <csignal>
#include <cstdio>

#include "als/cli/cli.hpp"
#include "als/recorder/recorder.hpp"
#include "als/runtime/logging.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

using namespace als;
using als::recorder::RecordOptions;

int main(int argc, char** argv) {
  CLI::App app{"als-record: record every als topic into MCAP; inspect, export and recover recordings", "als-record"};
  cli::add_version(app, "als-record");
  app.require_subcommand(1);

  RecordOptions ro;
  auto* rec = app.add_subcommand("record", "record the DDS domain until SIGINT/SIGTERM (or --duration)");
  rec->add_option("--output,-o", ro.output, "the recording (.mcap); it must not exist")->required();
  rec->add_option("--domain", ro.domain, "DDS domain id")->check(CLI::Range(0, 230));
  rec->add_option("--max-size-mb", ro.max_size_mb,
                  "start a new file at this size [MB], once the file holds a chunk (0: never)")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--max-duration-s", ro.max_duration_s, "start a new file after this long [s] (0: never)")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--duration", ro.duration_s, "stop after this long [s] (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--chunk-kb", ro.chunk_kb, "close a chunk at this many kB of records (and every second)")
      ->check(CLI::Range(1, 65536));
  rec->add_option("--zstd-level", ro.zstd_level, "zstd level of the chunks")->check(CLI::Range(1, 19));
  rec->add_flag("--radar-best-effort", ro.radar_best_effort, "read the radar best effort (a radar that writes so)");
  rec->add_option("--wait-for-tracker", ro.wait_for_tracker_s,
                  "before reading the radar, wait this long at most for a tracker's commands [s] (a simulator "
                  "waiting for the recorder then starts with the tracker's first command recorded)")
      ->check(CLI::Range(0.0, 600.0));
  rec->add_option("--stats-json", ro.stats_json, "write the counts (recorded, DDS lost and rejected) here at the end");
  cli::add_security_options(*rec, ro.security, "monitor");

  std::string info_path;
  auto* info = app.add_subcommand("info", "what a recording holds, as JSON");
  info->add_option("recording", info_path, "the .mcap file")->required()->check(CLI::ExistingFile);

  std::string export_path, export_dir;
  auto* exp = app.add_subcommand("export", "decode a recording into one CSV per topic");
  exp->add_option("--csv", export_dir, "the directory for radar.csv, commands.csv, plans.csv, truth.csv, status.csv, disposes.csv")
      ->required();
  exp->add_option("recording", export_path, "the .mcap file")->required()->check(CLI::ExistingFile);

  std::string recover_in, recover_out;
  auto* rcv = app.add_subcommand("recover", "copy every complete chunk of a damaged or cut recording into a whole one");
  rcv->add_option("in", recover_in, "the damaged .mcap file")->required()->check(CLI::ExistingFile);
  rcv->add_option("out", recover_out, "the new .mcap file (must not exist)")->required();

  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  runtime::setup_logging("als-record");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (rec->parsed()) return recorder::run_record(ro, g_stop);
    if (info->parsed()) return recorder::run_info(info_path);
    if (exp->parsed()) return recorder::run_export(export_path, export_dir);
    return recorder::run_recover(recover_in, recover_out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-record: error: %s\n", e.what());
    return 1;
  }
}
