#pragma once
// The wire types as JSON, one conversion for every tool that shows them
// (als-status, als-console, als-plan), and a JSON Schema of each for
// clients that want one (the Foxglove WebSocket protocol's channels).
// Field names are the IDL's, in its order (als_dds/wire_fields.hpp, the one
// list); enums are their lower-case names; a status groups its percentiles
// ({"p50", "p99", "max"}) and names its samples' fates.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "als.h"

namespace als::runtime {

const char* state_name(als_wire_TrackState s) noexcept;  //!< "acquiring", "tracking", "coasting", "lost"
const char* plan_kind_name(als_wire_PlanKind k) noexcept;  //!< "hold", "step", "sine", "ramp"

nlohmann::json to_json(const als_wire_RadarSample& s);
nlohmann::json to_json(const als_wire_PitchCommand& c);
nlohmann::json to_json(const als_wire_ApproachPlan& p);
nlohmann::json to_json(const als_wire_TrackerStatus& s);
nlohmann::json to_json(const als_wire_AircraftTruth& t);
nlohmann::json to_json(const als_wire_AircraftAirData& a);
nlohmann::json to_json(const als_wire_LateralSample& s);
nlohmann::json to_json(const als_wire_BankCommand& c);
nlohmann::json to_json(const als_wire_AircraftReport& r);

//! A tracker's status pages put back together: add() returns the whole
//! publication (page 0's figures, "pages", and every page's aircraft in
//! order) once every page with one stamp_ns has arrived, per tracker.
//! A page of a newer publication abandons an incomplete older one.
class StatusAssembler {
 public:
  std::optional<nlohmann::json> add(const als_wire_TrackerStatus& page);

 private:
  struct Partial {
    std::int64_t stamp_ns{0};
    std::vector<nlohmann::json> pages;
    std::size_t have{0};
  };
  std::map<std::uint32_t, Partial> trackers_;
};

//! A JSON Schema (draft 2020-12) of what to_json makes of each type.
nlohmann::json radar_sample_schema();
nlohmann::json pitch_command_schema();
nlohmann::json approach_plan_schema();
nlohmann::json tracker_status_schema();
nlohmann::json aircraft_truth_schema();
nlohmann::json aircraft_air_data_schema();
nlohmann::json lateral_sample_schema();
nlohmann::json bank_command_schema();
nlohmann::json aircraft_report_schema();

}  // namespace als::runtime
