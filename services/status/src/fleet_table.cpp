#include "als/status/fleet_table.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

namespace als::status {

namespace {
// Most urgent first: lost, coasting, acquiring, tracking.
int urgency(const std::string& state) {
  if (state == "lost") return 0;
  if (state == "coasting") return 1;
  if (state == "acquiring") return 2;
  return 3;
}
}  // namespace

std::string fleet_table(const std::map<unsigned, nlohmann::json>& fleet) {
  std::string out;
  const auto add = [&out](const char* fmt, auto... args) {
    char line[512];
    std::snprintf(line, sizeof line, fmt, args...);
    out += line;
  };
  std::vector<nlohmann::json> rows;
  for (const auto& [id, j] : fleet) {
    // The lateral axis's track of each aircraft, when its radar reports one.
    std::map<unsigned, nlohmann::json> lateral;
    if (j.contains("lateral"))
      for (const auto& l : j["lateral"]["aircraft"]) lateral[l["aircraft_id"].get<unsigned>()] = l;
    for (auto a : j["aircraft"]) {
      a["tracker_id"] = id;
      if (const auto l = lateral.find(a["aircraft_id"].get<unsigned>()); l != lateral.end()) a["lateral"] = l->second;
      rows.push_back(std::move(a));
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    const int ua = urgency(a["state"].get<std::string>()), ub = urgency(b["state"].get<std::string>());
    if (ua != ub) return ua < ub;
    return a["samples_rejected"].get<std::uint64_t>() > b["samples_rejected"].get<std::uint64_t>();
  });
  for (const auto& [id, j] : fleet)
    add("als tracker %u   %s   %u aircraft   ticks %llu   overruns %llu   deadline misses %llu   "
                "tick p99 %.1f us   age p99 %.1f us\n",
                id, j["wall_time"].get<std::string>().c_str(), j.value("aircraft_total", 0U),
                j["ticks"].get<unsigned long long>(), j["overruns"].get<unsigned long long>(),
                j["deadline_misses"].get<unsigned long long>(), j["tick_compute_ns"]["p99"].get<double>() / 1e3,
                j["sample_age_ns"]["p99"].get<double>() / 1e3);
  add("\n%7s %8s  %-9s %9s %10s %10s %10s %10s %9s %9s %12s %5s  %-15s %7s %9s  %-9s %11s\n", "tracker", "aircraft",
              "state", "in state", "received", "used", "rejected", "commands", "coasted", "lost", "pitch [mrad]", "plan",
              "approach", "to go", "wave-offs", "lateral", "bank [mrad]");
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
    std::string lateral_state = "-", bank = "";
    if (a.contains("lateral")) {
      lateral_state = a["lateral"]["state"].get<std::string>();
      char b[32];
      std::snprintf(b, sizeof b, "%.2f", a["lateral"]["last_bank_cmd_rad"].get<double>() * 1e3);
      bank = b;
    }
    add("%s%7u %8u  %-9s %8.1fs %10llu %10llu %10llu %10llu %9llu %9llu %12.2f %5llu  %-15s %7s %9s  %-9s %11s%s\n",
                alarm ? "\033[1;31m" : "", a["tracker_id"].get<unsigned>(),
                a["aircraft_id"].get<unsigned>(), a["state"].get<std::string>().c_str(),
                a["time_in_state_s"].get<double>(), a["samples_received"].get<unsigned long long>(),
                a["samples_used"].get<unsigned long long>(), a["samples_rejected"].get<unsigned long long>(),
                a["commands_sent"].get<unsigned long long>(), a["coasted_ticks"].get<unsigned long long>(),
                a["lost_ticks"].get<unsigned long long>(), a["last_pitch_cmd_rad"].get<double>() * 1e3,
                a["plan_revision"].get<unsigned long long>(), approach.c_str(), to_go.c_str(), waveoffs.c_str(),
                lateral_state.c_str(), bank.c_str(), alarm ? "\033[0m" : "");
  }
  return out;
}

}  // namespace als::status
