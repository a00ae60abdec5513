#pragma once
// Following als-tracker's status topic: each publication put together from
// its pages and printed as one JSON line, or the whole fleet redrawn as a
// table on the terminal (the latest of each tracker, most urgent first).

#include <atomic>
#include <cstdint>
#include <optional>

#include "als/runtime/dds_settings.hpp"

namespace als::status {

struct FollowOptions {
  std::uint64_t domain{0};
  runtime::SecuritySettings security{};
  std::optional<std::uint64_t> count;  //!< return after this many publications
  double timeout_s{0.0};               //!< return false when nothing arrives this long [s] (0: wait forever)
  bool table{false};                   //!< the fleet table on the terminal instead of JSON lines
};

//! Prints the status topic on standard output until count publications,
//! stop, or the timeout (then false, with the reason on standard error).
//! Throws std::exception when DDS fails.
bool follow(const FollowOptions& options, const std::atomic<bool>& stop);

}  // namespace als::status
