#pragma once
// The core's inputs and outputs on the wire (als.idl): the one mapping, for
// the tracker's DDS shell and for the offline re-run of a recorded feed.

#include "als.h"
#include "als/tracker/command.hpp"
#include "als/tracker/core.hpp"

namespace als::tracker {

als_wire_PitchCommand to_wire(const Command& c) noexcept;
//! An ApproachPlan as the core takes it (its reference, kind, geometry).
PlanInput plan_input_of(const als_wire_ApproachPlan& w);

}  // namespace als::tracker
