#include "als/tracker/command.hpp"

namespace als::tracker {

Command command_of(const AircraftTrack::Output& o, std::uint32_t aircraft_id, std::uint64_t seq,
                   std::int64_t answers_measured_at_ns) noexcept {
  Command c;
  c.aircraft_id = aircraft_id;
  c.seq = seq;
  c.answers_seq = o.answers_seq;
  c.slot = o.slot;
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

}  // namespace als::tracker
