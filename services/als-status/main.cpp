// als-status: prints als-tracker's status topic, one JSON object per line
// (one per publication, its pages put together).
//
//   als-status --count 1 --timeout 5     # the next status, then exit
//   als-status                           # follow until SIGINT
//   als-status --table                   # a live table on the terminal, most urgent first,
//                                        # every tracker of the fleet

#include <atomic>
#include <csignal>
#include <cstdio>
#include <optional>

#include "als/cli/cli.hpp"
#include "als/runtime/logging.hpp"
#include "als/status/follow.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"als-status: print als-tracker's status topic as JSON lines", "als-status"};
  als::cli::add_version(app, "als-status");
  std::uint64_t domain = 0;
  std::optional<std::uint64_t> count;
  double timeout_s = 0.0;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--count", count, "exit after this many status samples");
  bool table = false;
  app.add_flag("--table", table, "a live table on the terminal (most urgent aircraft first) instead of JSON lines");
  app.add_option("--timeout", timeout_s, "exit with status 1 when nothing arrives for this long [s] (0: wait forever)");
  als::cli::SecurityOptions sec;
  als::cli::add_security_options(app, sec, "monitor");
  if (const auto rc = als::cli::parse(app, argc, argv)) return *rc;
  als::runtime::setup_logging("als-status");  // stderr: stdout carries the JSON
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    als::status::FollowOptions o;
    o.domain = domain;
    o.security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
    o.count = count;
    o.timeout_s = timeout_s;
    o.table = table;
    if (!als::status::follow(o, g_stop)) return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-status: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
