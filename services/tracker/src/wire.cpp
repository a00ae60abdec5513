#include "als/tracker/wire.hpp"

#include "als/runtime/wire_plan.hpp"

namespace als::tracker {

als_wire_PitchCommand to_wire(const Command& c) noexcept {
  als_wire_PitchCommand w{};
  w.aircraft_id = c.aircraft_id;
  w.seq = c.seq;
  w.answers_seq = c.answers_seq;
  w.answers_measured_at_ns = c.answers_measured_at_ns;
  w.pitch_cmd_rad = c.pitch_cmd_rad;
  w.state = runtime::to_wire(c.state);
  w.reference_m = c.reference_m;
  w.position_m = c.position_m;
  w.error_m = c.error_m;
  w.ze_m = c.ze_m;
  w.error_rate_m_s = c.error_rate_m_s;
  w.error_acc_m_s2 = c.error_acc_m_s2;
  if (c.approach) {
    w.approach_phase = runtime::to_wire(c.phase);
    w.waveoff_reason = static_cast<als_wire_WaveOffReason>(c.waveoff_reason);
    w.time_to_go_s = c.time_to_go_s;
  }
  return w;
}

PlanInput plan_input_of(const als_wire_ApproachPlan& w) {
  PlanInput p{w.aircraft_id, w.revision, w.epoch_seq, runtime::from_wire(w), w.lockstep,
              w.kind == als_wire_PLAN_APPROACH, w.deck_phase_rad};
  p.geometry = runtime::geometry_of(w);
  p.geometry_digest = w.geometry_digest;
  return p;
}

}  // namespace als::tracker
