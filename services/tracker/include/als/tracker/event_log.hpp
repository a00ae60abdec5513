#pragma once
// The tracker's events in the log, throttled (approach phases excepted): at most kBurst messages of one
// kind per status period; the rest are counted and summarised, so a stream
// of bad samples cannot flood the log.

#include <array>
#include <cstdint>
#include <string_view>

#include "als/tracker/core.hpp"

namespace als::tracker {

class EventLog {
 public:
  //! axis: "" for the pitch axis's core, " (lateral)" for the lateral axis's,
  //! after the aircraft id in every message.
  explicit EventLog(std::string_view axis = "") : axis_(axis) {}
  void log(const Event& e);
  //! Reports what was suppressed in the period and starts a new one.
  void end_period();

 private:
  static constexpr std::uint64_t kBurst = 5;
  std::string_view axis_;
  std::array<std::uint64_t, Event::kKinds> counts_{};
};

}  // namespace als::tracker
