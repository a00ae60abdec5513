#include "als/plan/plan_request.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "als/runtime/wire_plan.hpp"

namespace als::plan {

Reference make_reference(const PlanRequest& q, const PlanContext& now) {
  Reference r;
  // Where the manoeuvre starts: an absolute hold's altitude, else --from,
  // else the reference the aircraft flies now (its commands, or its plan).
  if (q.kind == PlanRequest::Kind::kHold && q.altitude_m)
    r.start_m = *q.altitude_m;
  else if (q.from_m)
    r.start_m = *q.from_m;
  else if (now.reference_m)
    r.start_m = *now.reference_m;
  else if (now.plan)
    r.start_m = now.plan->start_m;
  else
    throw std::runtime_error("no current reference seen on DDS (no commands or plan for it): give --from");
  r.start_time_s = q.start_s;
  switch (q.kind) {
    case PlanRequest::Kind::kHold: r.kind = Reference::Kind::kHold; break;
    case PlanRequest::Kind::kStep:
      r.kind = Reference::Kind::kStep;
      r.step_height_m = q.height_m;
      break;
    case PlanRequest::Kind::kRamp:
    case PlanRequest::Kind::kGlide: {
      const bool glide = q.kind == PlanRequest::Kind::kGlide;
      const std::optional<double> to = glide && !q.to_m ? std::optional<double>(15.0) : q.to_m;
      r.kind = Reference::Kind::kRamp;
      r.ramp_rate_m_s = glide ? -q.speed_m_s * std::tan(q.angle_deg * M_PI / 180.0) : q.rate_m_s;
      r.ramp_clamped = to.has_value();
      r.ramp_end_m = to.value_or(0.0);
      break;
    }
  }
  r.validate();
  return r;
}

als_wire_ApproachPlan make_plan(const Reference& r, std::uint32_t aircraft_id, const PlanContext& now,
                                std::optional<std::uint64_t> revision, std::optional<bool> lockstep) {
  const std::uint64_t rev =
      revision ? *revision : std::max(now.plan ? now.plan->revision : 0, now.status_revision) + 1;
  const std::int64_t epoch = now.radar_seq ? static_cast<std::int64_t>(*now.radar_seq) + 1 : 0;
  auto wire = runtime::to_wire(r, aircraft_id, rev, epoch);
  wire.lockstep = lockstep ? *lockstep : now.plan ? now.plan->lockstep : false;
  return wire;
}

}  // namespace als::plan
