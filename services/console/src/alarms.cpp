#include "als/console/alarms.hpp"

#include "als/loop/aircraft_track.hpp"
#include "als/runtime/wire_json.hpp"

namespace als::console {

std::vector<Alarm> AlarmWatch::on_command(const als_wire_PitchCommand& c) {
  std::vector<Alarm> out;
  const auto it = state_.find(c.aircraft_id);
  const bool known = it != state_.end();
  const als_wire_TrackState before = known ? it->second : als_wire_TRACK_ACQUIRING;
  state_[c.aircraft_id] = c.state;
  if (known && before == c.state) return out;
  const auto id = std::to_string(c.aircraft_id);
  if (c.state == als_wire_TRACK_COASTING)
    out.push_back({c.aircraft_id, "warning", "coasting",
                   "aircraft " + id + ": track coasting (radar samples late or missing)"});
  else if (c.state == als_wire_TRACK_LOST)
    out.push_back({c.aircraft_id, "error", "lost", "aircraft " + id + ": track LOST, the lost policy commands"});
  else if (known && (before == als_wire_TRACK_COASTING || before == als_wire_TRACK_LOST))
    out.push_back({c.aircraft_id, "info", "recovered",
                   "aircraft " + id + ": " + runtime::state_name(c.state) + " again after " +
                       runtime::state_name(before)});
  return out;
}

std::vector<Alarm> AlarmWatch::on_status(const als_wire_TrackerStatus& s, std::int64_t now_ns) {
  std::vector<Alarm> out;
  last_status_ns_ = now_ns;
  if (silent_) {
    silent_ = false;
    out.push_back({0, "info", "tracker-back", "tracker " + std::to_string(s.tracker_id) + " publishes its status again"});
  }
  for (std::uint32_t i = 0; i < s.aircraft._length; ++i) {
    const auto& a = s.aircraft._buffer[i];
    auto& seen = rejected_[a.aircraft_id];
    const bool first = seen.empty();
    seen.resize(kSampleFates, 0);
    std::string reasons;
    std::uint64_t total = 0;
    for (std::size_t k = 2; k < kSampleFates; ++k) {
      const std::uint64_t now = a.samples_by_fate[k];
      if (!first && now > seen[k]) {
        reasons += (reasons.empty() ? "" : ", ") + std::to_string(now - seen[k]) + " " +
                   std::string(to_string(static_cast<SampleFate>(k)));
        total += now - seen[k];
      }
      seen[k] = now;
    }
    if (total > 0)
      out.push_back({a.aircraft_id, "warning", "rejected",
                     "aircraft " + std::to_string(a.aircraft_id) + ": " + std::to_string(total) +
                         " radar sample(s) rejected (" + reasons + ")"});
  }
  return out;
}

std::vector<Alarm> AlarmWatch::on_tick(std::int64_t now_ns, std::int64_t silent_after_ns) {
  std::vector<Alarm> out;
  if (last_status_ns_ != 0 && !silent_ && now_ns - last_status_ns_ > silent_after_ns) {
    silent_ = true;
    out.push_back({0, "error", "tracker-silent", "no tracker status for " +
                                                     std::to_string((now_ns - last_status_ns_) / 1000000) + " ms"});
  }
  return out;
}

}  // namespace als::console
