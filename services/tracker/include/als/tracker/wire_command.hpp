#pragma once
// The core's pitch command on the wire (als.idl's PitchCommand): the one
// mapping, for the tracker's DDS shell and for the offline re-run of a
// recorded feed.

#include "als.h"
#include "als/tracker/command.hpp"

namespace als::tracker {

als_wire_PitchCommand to_wire(const Command& c) noexcept;

}  // namespace als::tracker
