#pragma once
// The approach plan r(t) on the wire and back, and the wire's enums of
// libals' states: one conversion for the tracker, the simulator and the tools.

#include <cstdint>
#include <optional>

#include "als.h"
#include "als/approach/approach_guidance.hpp"
#include "als/loop/aircraft_track.hpp"
#include "als/loop/reference.hpp"

namespace als::runtime {

//! The plan r(t) on the wire; plan time t = (seq − epoch_seq) Δt.
als_wire_ApproachPlan to_wire(const Reference& r, std::uint32_t aircraft_id, std::uint64_t revision,
                              std::int64_t epoch_seq);
Reference from_wire(const als_wire_ApproachPlan& plan);
//! PLAN_APPROACH: the geometry the plan was made for, on the wire (profile,
//! glide slope, aim point, datum, and the digest of all of it) and back (the
//! four named fields; the rest as defaulted).
void set_geometry(als_wire_ApproachPlan& plan, const ApproachGeometryParams& g) noexcept;
ApproachGeometryParams geometry_of(const als_wire_ApproachPlan& plan) noexcept;

//! The wire's TrackState has libals' order.
inline als_wire_TrackState to_wire(TrackState s) noexcept {
  switch (s) {
    case TrackState::kAcquiring: return als_wire_TRACK_ACQUIRING;
    case TrackState::kTracking: return als_wire_TRACK_TRACKING;
    case TrackState::kCoasting: return als_wire_TRACK_COASTING;
    case TrackState::kLost: return als_wire_TRACK_LOST;
  }
  return als_wire_TRACK_LOST;
}

//! An approach's phase on the wire: PHASE_NONE first, then libals' order.
inline als_wire_ApproachPhase to_wire(ApproachPhase p) noexcept {
  return static_cast<als_wire_ApproachPhase>(static_cast<int>(p) + 1);
}
//! A wave-off's reason on the wire. The lateral limit has no enumerator in
//! the deployed enum (a peer built from it drops a sample with an unknown
//! one): it goes as WAVEOFF_NONE in PHASE_WAVE_OFF, which no other wave-off
//! uses, and an older peer still reads a wave-off.
inline als_wire_WaveOffReason to_wire(WaveOffReason r) noexcept {
  return r == WaveOffReason::kLateral ? als_wire_WAVEOFF_NONE : static_cast<als_wire_WaveOffReason>(r);
}
//! ... and back, with the phase it came in.
inline WaveOffReason waveoff_from_wire(als_wire_ApproachPhase phase, als_wire_WaveOffReason r) noexcept {
  if (phase == als_wire_PHASE_WAVE_OFF && r == als_wire_WAVEOFF_NONE) return WaveOffReason::kLateral;
  return static_cast<WaveOffReason>(r);
}
//! PHASE_NONE (or no enumerator): nullopt.
inline std::optional<ApproachPhase> phase_from_wire(als_wire_ApproachPhase p) noexcept {
  if (p == als_wire_PHASE_NONE || p > als_wire_PHASE_TOUCHDOWN) return std::nullopt;
  return static_cast<ApproachPhase>(static_cast<int>(p) - 1);
}

}  // namespace als::runtime
