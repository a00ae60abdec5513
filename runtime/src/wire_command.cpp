#include "als/runtime/wire_command.hpp"

#include "als/runtime/wire_plan.hpp"

namespace als::runtime {

Command command_of(const AircraftTrack::Output& o, std::uint32_t aircraft_id, std::uint64_t seq,
                   std::int64_t answers_measured_at_ns) noexcept {
  Command c;
  c.aircraft_id = aircraft_id;
  c.seq = seq;
  c.answers_seq = o.answers_seq;
  c.answers_measured_at_ns = answers_measured_at_ns;
  c.pitch_cmd_rad = o.command.pitch_cmd_rad;
  c.state = o.state;
  c.reference_m = o.reference_m;
  c.position_m = o.command.position_m;
  c.error_m = o.command.error_m;
  c.ze_m = o.command.ze_m;
  c.error_rate_m_s = o.command.ze_rate_m_s;
  c.error_acc_m_s2 = o.command.ze_acc_m_s2;
  return c;
}

als_wire_TrackState to_wire(TrackState s) noexcept {
  switch (s) {
    case TrackState::kAcquiring: return als_wire_TRACK_ACQUIRING;
    case TrackState::kTracking: return als_wire_TRACK_TRACKING;
    case TrackState::kCoasting: return als_wire_TRACK_COASTING;
    case TrackState::kLost: return als_wire_TRACK_LOST;
  }
  return als_wire_TRACK_LOST;
}

als_wire_PitchCommand to_wire(const Command& c) noexcept {
  als_wire_PitchCommand w{};
  w.aircraft_id = c.aircraft_id;
  w.seq = c.seq;
  w.answers_seq = c.answers_seq;
  w.answers_measured_at_ns = c.answers_measured_at_ns;
  w.pitch_cmd_rad = c.pitch_cmd_rad;
  w.state = to_wire(c.state);
  w.reference_m = c.reference_m;
  w.position_m = c.position_m;
  w.error_m = c.error_m;
  w.ze_m = c.ze_m;
  w.error_rate_m_s = c.error_rate_m_s;
  w.error_acc_m_s2 = c.error_acc_m_s2;
  if (c.approach) {
    w.approach_phase = to_wire(c.phase);
    w.waveoff_reason = static_cast<als_wire_WaveOffReason>(c.waveoff_reason);
    w.time_to_go_s = c.time_to_go_s;
  }
  return w;
}

}  // namespace als::runtime
