// als-console: the operator's live view of every approach, in a browser or
// in Foxglove / Lichtblick (the Foxglove WebSocket protocol on the same
// port). Joins DDS read-only, as the monitor identity.
//
//   export CYCLONEDDS_URI=file://$PWD/deploy/dds/cyclonedds-loopback.xml
//   als-console --domain 17 --pki-dir build/app/pki      # then open http://127.0.0.1:8470/

#include <sched.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <spdlog/spdlog.h>

#include "als/cli/cli.hpp"
#include "als/console/console.hpp"
#include "als/runtime/logging.hpp"

namespace {
als::console::Console* g_console = nullptr;
void on_signal(int) {
  if (g_console != nullptr) g_console->stop();
}

// The page's files: the installed copy beside the program, else the source tree's.
std::string find_web_root() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/als/console";
    if (std::filesystem::exists(installed / "index.html")) return installed.string();
  }
  return ALS_CONSOLE_WEB_SOURCE_DIR;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"als-console: the live approach view (web page and Foxglove WebSocket) over DDS", "als-console"};
  als::cli::add_version(app, "als-console");
  als::console::ConsoleSettings s;
  s.http.enabled = true;
  s.http.port = 8470;
  std::optional<std::string> web_root;
  app.add_option("--domain", s.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--address", s.http.address, "address to listen on (default 127.0.0.1: this host only)");
  app.add_option("--port", s.http.port, "TCP port (default 8470; 0: any free one, logged)")->check(CLI::Range(0, 65535));
  app.add_option("--max-clients", s.max_clients, "WebSocket clients at once (default 16)")->check(CLI::Range(1, 1024));
  app.add_option("--client-queue", s.client_queue, "messages queued per client before the oldest are dropped")
      ->check(CLI::Range(16, 1000000));
  app.add_option("--max-connections", s.http.max_connections, "HTTP connections at once (default 64)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--request-timeout", s.http.request_timeout_s, "an HTTP request must arrive within this [s]")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--idle-timeout", s.http.idle_timeout_s, "idle connections and silent WebSocket peers close after this [s]")
      ->check(CLI::Range(0.01, 86400.0));
  app.add_option("--tracker-silent", s.tracker_silent_s, "no tracker status this long raises an alarm [s]")
      ->check(CLI::Range(0.1, 3600.0));
  std::string scheduling = "idle";
  app.add_option("--scheduling", scheduling,
                 "idle (default: runs only on CPU time the loop leaves), batch or other (the kernel's default)")
      ->check(CLI::IsMember({"idle", "batch", "other"}));
  app.add_option("--web-root", web_root, "the page's files (default: installed share/als/console)")
      ->check(CLI::ExistingDirectory);
  als::cli::SecurityOptions sec;
  als::cli::add_security_options(app, sec, "monitor");
  if (const auto rc = als::cli::parse(app, argc, argv)) return *rc;
  als::runtime::setup_logging("als-console");
  s.security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
  s.web_root = web_root ? *web_root : find_web_root();
  // A monitor must not take CPU from the loop it watches: before any thread
  // exists (Cyclone's included, which inherit it), the whole console goes
  // to SCHED_IDLE. On a saturated machine the view lags (and counts its
  // drops); the loop does not.
  const int policy = scheduling == "idle" ? SCHED_IDLE : scheduling == "batch" ? SCHED_BATCH : SCHED_OTHER;
  sched_param param{};
  if (sched_setscheduler(0, policy, &param) != 0)
    spdlog::warn("scheduling {}: {} (the console runs with the default policy)", scheduling, std::strerror(errno));
  try {
    s.http.validate();
    als::console::Console console(s);
    g_console = &console;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    spdlog::info("console on http://{}:{}/ (Foxglove WebSocket: ws://{}:{}/), DDS domain {}", s.http.address,
                 console.port(), s.http.address, console.port(), s.domain_id);
    console.run();
    g_console = nullptr;
    const auto& c = console.counters();
    spdlog::info("stopped: {} samples received, {} frames sent, {} dropped, {} alarms, {} clients ({} refused)",
                 c.received.load(), c.sent.load(), c.dropped.load(), c.alarms.load(), c.clients_total.load(),
                 c.clients_refused.load());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
