#pragma once
// The topic names of als.idl, apart from any DDS header: the recorder's
// readers, a recording's channels and its readers all name them from here.

namespace als::dds {

inline constexpr const char* kRadarTopic = "als_radar_sample";
inline constexpr const char* kCommandTopic = "als_pitch_command";
inline constexpr const char* kPlanTopic = "als_approach_plan";
inline constexpr const char* kStatusTopic = "als_tracker_status";
inline constexpr const char* kTruthTopic = "als_aircraft_truth";
inline constexpr const char* kReportTopic = "als_aircraft_report";
inline constexpr const char* kAirDataTopic = "als_aircraft_air_data";
inline constexpr const char* kLateralTopic = "als_lateral_sample";
inline constexpr const char* kBankTopic = "als_bank_command";
//! The lateral axis's core's status: a TrackerStatus (its last_pitch_cmd_rad the bank).
inline constexpr const char* kLateralStatusTopic = "als_lateral_status";

}  // namespace als::dds
