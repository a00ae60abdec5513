#pragma once
// The one clock of the programs, and the one conversion of durations.
//
// CLOCK_MONOTONIC for every interval; seconds (the config's unit) become
// nanoseconds (the clock's and DDS's unit) through als::to_ns() only.

#include <cstdint>

#include "als/units.hpp"

namespace als::runtime {

//! CLOCK_MONOTONIC [ns].
std::int64_t monotonic_ns() noexcept;

//! Sleeps until the absolute CLOCK_MONOTONIC time t_ns (no drift: deadlines
//! are accumulated, never relative).
void sleep_until_ns(std::int64_t t_ns) noexcept;

using als::to_ns;
using als::to_s;

}  // namespace als::runtime
