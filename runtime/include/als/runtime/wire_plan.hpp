#pragma once
// The approach plan r(t) on the wire and back: one conversion for the
// tracker, the simulator and the tools.

#include <cstdint>

#include "als.h"
#include "als/loop/reference.hpp"

namespace als::runtime {

//! The plan r(t) on the wire; plan time t = (seq − epoch_seq) Δt.
als_wire_ApproachPlan to_wire(const Reference& r, std::uint32_t aircraft_id, std::uint64_t revision,
                              std::int64_t epoch_seq);
Reference from_wire(const als_wire_ApproachPlan& plan);

}  // namespace als::runtime
