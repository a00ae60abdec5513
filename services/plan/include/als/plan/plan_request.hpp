#pragma once
// An operator's change of an approach plan, as als-plan takes it, turned into
// the plan on the wire: from the aircraft's current reference, starting at
// its next radar slot, one revision above the highest seen.

#include <cstdint>
#include <optional>

#include "als.h"
#include "als/loop/reference.hpp"

namespace als::plan {

struct PlanRequest {
  enum class Kind { kHold, kStep, kRamp, kGlide };
  Kind kind{Kind::kHold};
  std::optional<double> from_m;      //!< r(0) [m]; default: the current reference
  double start_s{0.0};               //!< plan time of the manoeuvre [s]
  std::optional<double> altitude_m;  //!< hold [m]
  double height_m{0.0};              //!< step [m]
  double rate_m_s{0.0};              //!< ramp [m/s]
  std::optional<double> to_m;        //!< ramp, glide: where it stops [m] (glide default 15 m)
  double angle_deg{3.0};             //!< glide slope [deg]
  double speed_m_s{57.0};            //!< glide ground speed [m/s]
};

//! What the wire says of the aircraft now.
struct PlanContext {
  std::optional<std::uint64_t> radar_seq;     //!< its latest radar sample
  std::optional<double> reference_m;          //!< its latest command's reference
  std::optional<als_wire_ApproachPlan> plan;  //!< the plan on the topic
  std::uint64_t status_revision{0};           //!< the tracker's revision in force
};

//! r(t) for the request (a glide is a ramp at −speed·tan(angle)); throws
//! std::runtime_error when no current reference is known and none is given,
//! ParameterError for an invalid plan.
Reference make_reference(const PlanRequest& request, const PlanContext& now);

//! The plan on the wire: revision one above the highest seen (unless given),
//! time 0 at the next radar slot (slot 0 when none was seen), lockstep as the
//! plan in force unless given.
als_wire_ApproachPlan make_plan(const Reference& r, std::uint32_t aircraft_id, const PlanContext& now,
                                std::optional<std::uint64_t> revision, std::optional<bool> lockstep);

}  // namespace als::plan
