#pragma once
// The pitch command as the tracker's core makes it: what a track answers, and
// the approach monitor's fields. No DDS: the shell maps it to the wire
// (wire.hpp).

#include <cstdint>

#include "als/approach/approach_guidance.hpp"
#include "als/loop/aircraft_track.hpp"

namespace als::tracker {

//! answers_seq of a command that answers no radar sample (a track's final).
inline constexpr std::uint64_t kAnswersNoSample = ~std::uint64_t{0};

//! One pitch command.
struct Command {
  std::uint32_t aircraft_id{0};
  std::uint64_t seq{0};                   //!< [-] per aircraft, from 1
  std::uint64_t answers_seq{0};           //!< [-] the radar sample it answers (kAnswersNoSample: none)
  std::uint64_t slot{0};                  //!< [-] the radar slot it is the command of (a coasting one's too)
  std::int64_t answers_measured_at_ns{0}; //!< [ns] that sample's measured_at, echoed
  double pitch_cmd_rad{0.0};              //!< [rad]
  TrackState state{TrackState::kAcquiring};
  double reference_m{0.0}, position_m{0.0}, error_m{0.0}, ze_m{0.0};  //!< [m]
  double error_rate_m_s{0.0};             //!< [m/s]
  double error_acc_m_s2{0.0};             //!< [m/s²]
  bool approach{false};                   //!< the plan is an approach: the fields below apply
  ApproachPhase phase{ApproachPhase::kAcquired};
  WaveOffReason waveoff_reason{WaveOffReason::kNone};
  double time_to_go_s{0.0};               //!< [s]
};

//! A track's answer as command number seq of an aircraft (no approach
//! fields: the core's approach monitor adds them).
Command command_of(const AircraftTrack::Output& o, std::uint32_t aircraft_id, std::uint64_t seq,
                   std::int64_t answers_measured_at_ns) noexcept;

}  // namespace als::tracker
