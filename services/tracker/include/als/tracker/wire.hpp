#pragma once
// The core's inputs and outputs on the wire (als.idl): the one mapping, for
// the tracker's DDS shell and for the offline re-run of a recorded feed.

#include "als.h"
#include "als/tracker/command.hpp"
#include "als/tracker/core.hpp"

namespace als::tracker {

als_wire_PitchCommand to_wire(const Command& c) noexcept;
//! The overloads by the wire type a sink writes.
inline als_wire_PitchCommand to_wire(const Command& c, als_wire_PitchCommand) noexcept { return to_wire(c); }
//! A lateral track's command as a bank command (its pitch_cmd_rad the bank).
als_wire_BankCommand to_wire(const Command& c, als_wire_BankCommand) noexcept;
//! A sample off the wire as the core takes it (age and writer filled in by the shell).
RadarInput input_of(const als_wire_RadarSample& s) noexcept;
//! The lateral deviation in the tracked coordinate's place.
RadarInput input_of(const als_wire_LateralSample& s) noexcept;
//! An ApproachPlan as the core takes it (its reference, kind, geometry).
PlanInput plan_input_of(const als_wire_ApproachPlan& w);

}  // namespace als::tracker
