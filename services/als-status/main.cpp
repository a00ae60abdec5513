// als-status: prints als-tracker's status topic, one JSON object per line
// (one per publication, its pages put together).
//
//   als-status --count 1 --timeout 5     # the next status, then exit
//   als-status                           # follow until SIGINT
//   als-status --table                   # a live table on the terminal, most urgent first,
//                                        # every tracker of the fleet

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "als/cli/cli.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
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

// Most urgent first: lost, coasting, acquiring, tracking; then the most rejections.
int urgency(const std::string& state) {
  if (state == "lost") return 0;
  if (state == "coasting") return 1;
  if (state == "acquiring") return 2;
  return 3;
}

// The live table: the terminal cleared and redrawn on every status, every
// tracker of the fleet (each shard's primary and standby) with its aircraft.
void print_table(const std::map<unsigned, nlohmann::json>& fleet) {
  std::vector<nlohmann::json> rows;
  for (const auto& [id, j] : fleet)
    for (auto a : j["aircraft"]) {
      a["tracker_id"] = id;
      rows.push_back(std::move(a));
    }
  std::stable_sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    const int ua = urgency(a["state"].get<std::string>()), ub = urgency(b["state"].get<std::string>());
    if (ua != ub) return ua < ub;
    return a["samples_rejected"].get<std::uint64_t>() > b["samples_rejected"].get<std::uint64_t>();
  });
  std::printf("\033[H\033[2J");
  for (const auto& [id, j] : fleet)
    std::printf("als tracker %u   %s   %u aircraft   ticks %llu   overruns %llu   deadline misses %llu   "
                "tick p99 %.1f us   age p99 %.1f us\n",
                id, j["wall_time"].get<std::string>().c_str(), j.value("aircraft_total", 0U),
                j["ticks"].get<unsigned long long>(), j["overruns"].get<unsigned long long>(),
                j["deadline_misses"].get<unsigned long long>(), j["tick_compute_ns"]["p99"].get<double>() / 1e3,
                j["sample_age_ns"]["p99"].get<double>() / 1e3);
  std::printf("\n%7s %8s  %-9s %9s %10s %10s %10s %10s %9s %9s %12s %5s  %-15s %7s %s\n", "tracker", "aircraft",
              "state", "in state", "received", "used", "rejected", "commands", "coasted", "lost", "pitch [mrad]", "plan",
              "approach", "to go", "wave-offs");
  for (const auto& a : rows) {
    const std::string phase = a.value("approach_phase", std::string("none"));
    const bool alarm = urgency(a["state"].get<std::string>()) < 2 || phase == "wave-off";
    std::string approach = "-", to_go = "", waveoffs = "";
    if (phase != "none") {
      approach = phase == "wave-off" ? "wave-off:" + a.value("waveoff_reason", std::string("?")) : phase;
      char b[32];
      std::snprintf(b, sizeof b, "%.1fs", a.value("time_to_go_s", 0.0));
      to_go = b;
      waveoffs = std::to_string(a.value("waveoffs", 0ULL));
    }
    std::printf("%s%7u %8u  %-9s %8.1fs %10llu %10llu %10llu %10llu %9llu %9llu %12.2f %5llu  %-15s %7s %s%s\n",
                alarm ? "\033[1;31m" : "", a["tracker_id"].get<unsigned>(),
                a["aircraft_id"].get<unsigned>(), a["state"].get<std::string>().c_str(),
                a["time_in_state_s"].get<double>(), a["samples_received"].get<unsigned long long>(),
                a["samples_used"].get<unsigned long long>(), a["samples_rejected"].get<unsigned long long>(),
                a["commands_sent"].get<unsigned long long>(), a["coasted_ticks"].get<unsigned long long>(),
                a["lost_ticks"].get<unsigned long long>(), a["last_pitch_cmd_rad"].get<double>() * 1e3,
                a["plan_revision"].get<unsigned long long>(), approach.c_str(), to_go.c_str(), waveoffs.c_str(),
                alarm ? "\033[0m" : "");
  }
  std::fflush(stdout);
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
        if (table) {
          fleet[s.tracker_id] = j;
          print_table(fleet);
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
