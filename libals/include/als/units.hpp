#pragma once
// The one conversion between the config's durations (seconds, double) and
// the clock's and DDS's (nanoseconds, int64). Every program converts here.

#include <cstdint>

namespace als {

//! seconds → nanoseconds, rounded to the nearest.
constexpr std::int64_t to_ns(double seconds) noexcept {
  return static_cast<std::int64_t>(seconds * 1e9 + (seconds >= 0.0 ? 0.5 : -0.5));
}
//! nanoseconds → seconds.
constexpr double to_s(std::int64_t ns) noexcept { return static_cast<double>(ns) * 1e-9; }

}  // namespace als
