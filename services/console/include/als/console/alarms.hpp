#pragma once
// What the console raises for an operator, from what the tracker says:
//   a track that starts coasting (warning) or goes lost (error), and its
//   recovery (info), from the commands' track state;
//   samples rejected since the last status (warning), per aircraft and
//   reason, from the status ledgers;
//   a tracker whose status stopped (error) and came back (info).
// A pure value type: fed messages, it returns the alarms they raise.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "als.h"

namespace als::console {

struct Alarm {
  std::uint32_t aircraft_id{0};  //!< 0: not one aircraft's (the tracker)
  std::string level;             //!< info, warning, error
  std::string kind;              //!< coasting, lost, recovered, rejected, tracker-silent, tracker-back
  std::string message;
};

class AlarmWatch {
 public:
  std::vector<Alarm> on_command(const als_wire_PitchCommand& c);
  std::vector<Alarm> on_status(const als_wire_TrackerStatus& s, std::int64_t now_ns);
  //! Called periodically: a tracker silent for silent_after_ns raises once.
  std::vector<Alarm> on_tick(std::int64_t now_ns, std::int64_t silent_after_ns);

 private:
  std::map<std::uint32_t, als_wire_TrackState> state_;
  std::map<std::uint32_t, std::vector<std::uint64_t>> rejected_;  //!< by fate, at the last status
  std::int64_t last_status_ns_{0};
  bool silent_{false};
};

}  // namespace als::console
