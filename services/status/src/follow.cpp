#include "als/status/follow.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "als/runtime/clock.hpp"
#include "als/runtime/wire_json.hpp"
#include "als/status/fleet_table.hpp"
#include "als_dds/topics.hpp"

namespace als::status {
namespace {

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

// A lateral core's status in its own words: the bank command under its
// name, no approach fields (the pitch axis's monitor runs the approach).
nlohmann::json lateral_json(nlohmann::json j) {
  for (auto& a : j["aircraft"]) {
    a["last_bank_cmd_rad"] = a["last_pitch_cmd_rad"];
    for (const char* k : {"last_pitch_cmd_rad", "approach_phase", "waveoff_reason", "time_to_go_s",
                          "approach_transitions", "waveoffs", "uncouples"})
      a.erase(k);
  }
  return j;
}

}  // namespace

bool follow(const FollowOptions& o, const std::atomic<bool>& stop) {
  dds::Participant participant = runtime::open_participant(o.domain, o.security, "als-status");
  dds::Topic<als_wire_TrackerStatus> topic(participant, dds::status_qos());
  dds::Reader<als_wire_TrackerStatus> reader(participant, topic, dds::status_qos());
  dds::ReadCondition ready(reader);
  dds::WaitSet ws(participant);
  ws.attach(ready, 1);
  // The lateral axis's tracks (als_lateral_status, a TrackerStatus of its
  // own): each tracker's latest goes into its next publication as "lateral".
  struct Lateral {
    Lateral(const dds::Participant& p)
        : topic(p, dds::kLateralStatusTopic, dds::status_qos()), reader(p, topic, dds::status_qos()), ready(reader) {}
    dds::Topic<als_wire_TrackerStatus> topic;
    dds::Reader<als_wire_TrackerStatus> reader;
    dds::ReadCondition ready;
  };
  std::optional<Lateral> lateral;
  try {
    lateral.emplace(participant);
    ws.attach(lateral->ready, 2);
  } catch (const dds::Error& e) {
    if (!dds::not_permitted(e)) throw;
    std::fprintf(stderr, "als-status: the permissions do not grant %s: the lateral axis is not shown\n",
                 dds::kLateralStatusTopic);
  }
  runtime::StatusAssembler lateral_pages;
  std::map<unsigned, nlohmann::json> lateral_latest;
  std::uint64_t printed = 0;
  runtime::StatusAssembler pages;
  std::map<unsigned, nlohmann::json> fleet;  // the table: the latest of each tracker
  std::int64_t last = runtime::monotonic_ns();
  std::array<dds_attach_t, 2> triggered{};
  while (!stop && (!o.count || printed < *o.count)) {
    ws.wait(to_ns(0.1), triggered);
    if (lateral)
      lateral->reader.take_loaned([&](const als_wire_TrackerStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        if (auto whole = lateral_pages.add(s)) lateral_latest[s.tracker_id] = lateral_json(std::move(*whole));
      });
    reader.take_loaned([&](const als_wire_TrackerStatus& s, const dds_sample_info_t& info) {
      if (!info.valid_data || (o.count && printed >= *o.count)) return;
      auto whole = pages.add(s);  // a publication is printed once all its pages are in
      if (!whole) return;
      auto& j = *whole;
      j["wall_time"] = wall_time();
      if (const auto l = lateral_latest.find(s.tracker_id); l != lateral_latest.end()) j["lateral"] = l->second;
      if (o.table) {  // the terminal cleared and redrawn on every status
        fleet[s.tracker_id] = j;
        std::printf("\033[H\033[2J%s", fleet_table(fleet).c_str());
      } else {
        std::printf("%s\n", j.dump().c_str());
      }
      std::fflush(stdout);
      ++printed;
      last = runtime::monotonic_ns();
    });
    if (o.timeout_s > 0 && runtime::monotonic_ns() - last > to_ns(o.timeout_s)) {
      std::fprintf(stderr, "als-status: no status on domain %llu for %.1f s\n",
                   static_cast<unsigned long long>(o.domain), o.timeout_s);
      return false;
    }
  }
  return true;
}

}  // namespace als::status
