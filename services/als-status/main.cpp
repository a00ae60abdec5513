// als-status: prints als-tracker's status topic, one JSON object per line.
//
//   als-status --count 1 --timeout 5     # the next status, then exit
//   als-status                           # follow until SIGINT

#include <atomic>
#include <csignal>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "als/cli/cli.hpp"
#include "als/loop/aircraft_track.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/logging.hpp"
#include "als_dds/topics.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

const char* state_name(als_wire_TrackState s) {
  switch (s) {
    case als_wire_TRACK_ACQUIRING: return "acquiring";
    case als_wire_TRACK_TRACKING: return "tracking";
    case als_wire_TRACK_COASTING: return "coasting";
    case als_wire_TRACK_LOST: return "lost";
  }
  return "?";
}

nlohmann::json to_json(const als_wire_TrackerStatus& s) {
  nlohmann::json j = {{"tracker_id", s.tracker_id},
                      {"stamp_ns", s.stamp_ns},
                      {"ticks", s.ticks},
                      {"overruns", s.overruns},
                      {"deadline_misses", s.deadline_misses},
                      {"samples_received", s.samples_received},
                      {"samples_used", s.samples_used},
                      {"samples_superseded", s.samples_superseded},
                      {"samples_rejected", s.samples_rejected},
                      {"aircraft_dropped", s.aircraft_dropped},
                      {"tick_compute_ns", {{"p50", s.tick_compute_p50_ns}, {"p99", s.tick_compute_p99_ns},
                                           {"max", s.tick_compute_max_ns}}},
                      {"sample_age_ns", {{"p50", s.sample_age_p50_ns}, {"p99", s.sample_age_p99_ns},
                                         {"max", s.sample_age_max_ns}}},
                      {"aircraft", nlohmann::json::array()}};
  for (std::uint32_t i = 0; i < s.aircraft._length; ++i) {
    const auto& a = s.aircraft._buffer[i];
    nlohmann::json fates;
    for (std::size_t k = 0; k < als::kSampleFates; ++k)
      fates[std::string(als::to_string(static_cast<als::SampleFate>(k)))] = a.samples_by_fate[k];
    j["aircraft"].push_back({{"aircraft_id", a.aircraft_id}, {"state", state_name(a.state)},
                             {"time_in_state_s", a.time_in_state_s}, {"transitions", a.transitions},
                             {"reacquisitions", a.reacquisitions},
                             {"samples_received", a.samples_received}, {"samples_used", a.samples_used},
                             {"samples_superseded", a.samples_superseded},
                             {"samples_rejected", a.samples_rejected}, {"samples_by_fate", fates},
                             {"commands_sent", a.commands_sent}, {"coasted_ticks", a.coasted_ticks},
                             {"lost_ticks", a.lost_ticks}, {"last_seq", a.last_seq},
                             {"last_pitch_cmd_rad", a.last_pitch_cmd_rad}});
  }
  return j;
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
  app.add_option("--timeout", timeout_s, "exit with status 1 when nothing arrives for this long [s] (0: wait forever)");
  als::cli::SecurityOptions sec;
  als::cli::add_security_options(app, sec, "monitor");
  if (const auto rc = als::cli::parse(app, argc, argv)) return *rc;
  als::runtime::setup_logging("als-status");  // stderr: stdout carries the JSON
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    auto security = als::runtime::SecuritySettings::of(sec.identity);
    security.enabled = !sec.open;
    security.pki_dir = sec.pki_dir;
    als::dds::Participant participant = als::runtime::open_participant(domain, security, "als-status");
    als::dds::Topic<als_wire_TrackerStatus> topic(participant, als::dds::status_qos());
    als::dds::Reader<als_wire_TrackerStatus> reader(participant, topic, als::dds::status_qos());
    als::dds::ReadCondition ready(reader);
    als::dds::WaitSet ws(participant);
    ws.attach(ready, 1);
    std::uint64_t printed = 0;
    std::int64_t last = als::runtime::monotonic_ns();
    std::array<dds_attach_t, 1> triggered{};
    while (!g_stop && (!count || printed < *count)) {
      ws.wait(als::to_ns(0.1), triggered);
      reader.take_loaned([&](const als_wire_TrackerStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data || (count && printed >= *count)) return;
        std::printf("%s\n", to_json(s).dump().c_str());
        std::fflush(stdout);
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
