// als-status: prints als-tracker's status topic, one JSON object per line
// (one per publication, its pages put together).
//
//   als-status --count 1 --timeout 5     # the next status, then exit
//   als-status                           # follow until SIGINT
//   als-status --table                   # a live table on the terminal, most urgent first,
//                                        # every tracker of the fleet

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "als/cli/cli.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/fleet_table.hpp"
#include "als/runtime/logging.hpp"
#include "als/runtime/wire_json.hpp"
#include "als_dds/topics.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// Wall-clock time, ISO 8601 UTC with milliseconds: when the record arrived.
std::string wall_time() {
  const auto now = std::chrono::system_clock::now();
  const auto t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03lldZ", buf, static_cast<long long>(ms));
  return out;
}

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
    const auto security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
    als::dds::Participant participant = als::runtime::open_participant(domain, security, "als-status");
    als::dds::Topic<als_wire_TrackerStatus> topic(participant, als::dds::status_qos());
    als::dds::Reader<als_wire_TrackerStatus> reader(participant, topic, als::dds::status_qos());
    als::dds::ReadCondition ready(reader);
    als::dds::WaitSet ws(participant);
    ws.attach(ready, 1);
    std::uint64_t printed = 0;
    als::runtime::StatusAssembler pages;
    std::map<unsigned, nlohmann::json> fleet;  // --table: the latest of each tracker
    std::int64_t last = als::runtime::monotonic_ns();
    std::array<dds_attach_t, 1> triggered{};
    while (!g_stop && (!count || printed < *count)) {
      ws.wait(als::to_ns(0.1), triggered);
      reader.take_loaned([&](const als_wire_TrackerStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data || (count && printed >= *count)) return;
        auto whole = pages.add(s);  // a publication is printed once all its pages are in
        if (!whole) return;
        auto& j = *whole;
        j["wall_time"] = wall_time();
        if (table) {  // the terminal cleared and redrawn on every status
          fleet[s.tracker_id] = j;
          std::printf("\033[H\033[2J%s", als::runtime::fleet_table(fleet).c_str());
          std::fflush(stdout);
        } else {
          std::printf("%s\n", j.dump().c_str());
          std::fflush(stdout);
        }
        ++printed;
        last = als::runtime::monotonic_ns();
      });
      if (timeout_s > 0 && als::runtime::monotonic_ns() - last > als::to_ns(timeout_s)) {
        std::fprintf(stderr, "als-status: no status on domain %llu for %.1f s\n",
                     static_cast<unsigned long long>(domain), timeout_s);
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-status: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
