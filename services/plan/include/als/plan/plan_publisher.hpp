#pragma once
// als-plan's work on DDS: look at what an aircraft flies now (its radar slot,
// its reference, the plan on the topic, the tracker's revision in force),
// publish the operator's change as its next plan revision, and wait until the
// tracker's status reports that revision in force.

#include <cstdint>
#include <optional>

#include "als.h"
#include "als/runtime/dds_settings.hpp"
#include "als/plan/plan_request.hpp"
#include "als_dds/dds.hpp"

namespace als::plan {

struct PlanChange {
  std::uint32_t aircraft_id{0};
  PlanRequest request;
  std::optional<std::uint64_t> revision;  //!< default: one above the highest seen
  std::optional<bool> lockstep;           //!< default: as the plan in force
  double timeout_s{10.0};                 //!< give up after this long [s]
  runtime::ShardSettings shard;                    //!< the fleet's: the plan goes to the aircraft's shard
};

struct PlanOutcome {
  bool applied{false};
  double after_s{0.0};           //!< from the start to the tracker's status naming the revision [s]
  als_wire_ApproachPlan plan{};  //!< what was written
  bool status_seen{false};       //!< any tracker status arrived
};

//! Looks (up to 3 s, or the timeout), writes the plan, waits for it to be in
//! force. Throws on a DDS error or an invalid plan (make_reference, make_plan).
PlanOutcome publish_plan(const dds::Participant& participant, const PlanChange& change);

}  // namespace als::plan
