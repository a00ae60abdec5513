#pragma once
// The fleet as a table for a terminal: every tracker's status (each shard's
// primary and standby) with its aircraft, the most urgent first (lost,
// coasting, acquiring, tracking; then the most rejections); alarms in red.

#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace als::status {

//! fleet: tracker id → its latest whole publication (wire_json, with "wall_time").
std::string fleet_table(const std::map<unsigned, nlohmann::json>& fleet);

}  // namespace als::status
