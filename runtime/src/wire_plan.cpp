#include "als/runtime/wire_plan.hpp"

namespace als::runtime {

namespace {

// The plan's fields have the same names in Reference and on the wire: one
// copy serves both directions.
template <class From, class To>
void copy_plan_fields(const From& f, To& t) {
  t.start_m = f.start_m;
  t.start_time_s = f.start_time_s;
  t.step_height_m = f.step_height_m;
  t.sine_amplitude_m = f.sine_amplitude_m;
  t.sine_frequency_rad_s = f.sine_frequency_rad_s;
  t.ramp_rate_m_s = f.ramp_rate_m_s;
  t.ramp_clamped = f.ramp_clamped;
  t.ramp_end_m = f.ramp_end_m;
}

struct KindPair {
  Reference::Kind kind;
  als_wire_PlanKind wire;
};
constexpr KindPair kKinds[] = {{Reference::Kind::kHold, als_wire_PLAN_HOLD},
                               {Reference::Kind::kStep, als_wire_PLAN_STEP},
                               {Reference::Kind::kSine, als_wire_PLAN_SINE},
                               {Reference::Kind::kRamp, als_wire_PLAN_RAMP}};

}  // namespace

als_wire_ApproachPlan to_wire(const Reference& r, std::uint32_t aircraft_id, std::uint64_t revision,
                              std::int64_t epoch_seq) {
  als_wire_ApproachPlan p{};
  p.aircraft_id = aircraft_id;
  p.revision = revision;
  p.epoch_seq = epoch_seq;
  p.kind = als_wire_PLAN_HOLD;
  for (const auto& k : kKinds)
    if (k.kind == r.kind) p.kind = k.wire;
  copy_plan_fields(r, p);
  return p;
}

Reference from_wire(const als_wire_ApproachPlan& p) {
  Reference r;
  r.kind = Reference::Kind::kHold;  // an unknown kind from another sender holds
  for (const auto& k : kKinds)
    if (k.wire == p.kind) r.kind = k.kind;
  copy_plan_fields(p, r);
  return r;
}

void set_geometry(als_wire_ApproachPlan& plan, const ApproachGeometryParams& g) noexcept {
  plan.approach_profile = g.profile == ApproachProfile::kCarrier ? 1 : 0;
  plan.glide_slope_deg = g.glide_slope_deg;
  plan.aim_point_m = g.aim_point_m;
  plan.radar_datum_m = g.radar_datum_m;
  plan.geometry_digest = geometry_digest(g);
}

ApproachGeometryParams geometry_of(const als_wire_ApproachPlan& plan) noexcept {
  ApproachGeometryParams g;
  g.profile = plan.approach_profile == 1 ? ApproachProfile::kCarrier : ApproachProfile::kRunway;
  g.glide_slope_deg = plan.glide_slope_deg;
  g.aim_point_m = plan.aim_point_m;
  g.radar_datum_m = plan.radar_datum_m;
  return g;
}

}  // namespace als::runtime
