#pragma once
// What als-sim flies for one command line: a single run, or an approach
// campaign in waves of up to sim.aircraft aircraft (the ids repeat: each
// wave's plans start new approaches), with its outputs.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "als/sim/config.hpp"
#include "als/sim/fault_schedule.hpp"

namespace als::sim {

struct FlightRequest {
  std::optional<std::uint64_t> runs;   //!< approach: runs 0..N−1 of the campaign (else one run)
  std::optional<std::string> csv;      //!< every sample of every aircraft ("-": standard output)
  std::optional<std::string> summary;  //!< the summary as JSON ("-": standard output, no text summary)
  std::optional<std::string> runs_csv; //!< approach: every run, als-study montecarlo's columns
};

//! Flies c as asked (the real-time set-up, each wave's simulator, its
//! metrics endpoint, the outputs). Throws std::exception on a failure;
//! returns early, with what was flown written, once stop is set.
void fly(const SimConfig& c, const FlightRequest& request, const ProcessFaults& faults, const std::atomic<bool>& stop);

}  // namespace als::sim
