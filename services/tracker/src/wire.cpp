#include "als/tracker/wire.hpp"

#include "als/runtime/wire_plan.hpp"

namespace als::tracker {

namespace {

//! The fields both axes' commands have, in the same order and units.
template <class W>
W common_wire(const Command& c) noexcept {
  W w{};
  w.aircraft_id = c.aircraft_id;
  w.seq = c.seq;
  w.answers_seq = c.answers_seq;
  w.answers_measured_at_ns = c.answers_measured_at_ns;
  w.state = runtime::to_wire(c.state);
  w.reference_m = c.reference_m;
  w.position_m = c.position_m;
  w.error_m = c.error_m;
  w.ze_m = c.ze_m;
  w.error_rate_m_s = c.error_rate_m_s;
  w.error_acc_m_s2 = c.error_acc_m_s2;
  return w;
}

}  // namespace

als_wire_PitchCommand to_wire(const Command& c) noexcept {
  auto w = common_wire<als_wire_PitchCommand>(c);
  w.pitch_cmd_rad = c.pitch_cmd_rad;
  if (c.approach) {
    w.approach_phase = runtime::to_wire(c.phase);
    w.waveoff_reason = runtime::to_wire(c.waveoff_reason);
    w.time_to_go_s = c.time_to_go_s;
  }
  return w;
}

als_wire_BankCommand to_wire(const Command& c, als_wire_BankCommand) noexcept {
  auto w = common_wire<als_wire_BankCommand>(c);
  w.bank_cmd_rad = c.pitch_cmd_rad;
  return w;
}

RadarInput input_of(const als_wire_RadarSample& s) noexcept {
  return {s.aircraft_id, s.seq, s.measured_at_ns, s.altitude_m, s.range_m, 0, 0};
}

RadarInput input_of(const als_wire_LateralSample& s) noexcept {
  return {s.aircraft_id, s.seq, s.measured_at_ns, s.lateral_m, s.range_m, 0, 0};
}

PlanInput plan_input_of(const als_wire_ApproachPlan& w) {
  PlanInput p{w.aircraft_id, w.revision, w.epoch_seq, runtime::from_wire(w), w.lockstep,
              w.kind == als_wire_PLAN_APPROACH, w.deck_phase_rad};
  p.geometry = runtime::geometry_of(w);
  p.geometry_digest = w.geometry_digest;
  return p;
}

}  // namespace als::tracker
