#pragma once
// Each wire struct's members in als.idl's order, with name and unit: the one
// list that the CDR codec (record/wire_cdr), JSON and its schema
// (runtime/wire_json) and the recordings' CSV export and import
// (record/csv) walk. A member added to als.idl is added here, once.
//
//   for_each_field(s, f)   calls f(name, unit, member) for every member of s
//                          (s const or not; "-": dimensionless or a count)
//
// TrackerStatus lists the members before its aircraft sequence: a walker
// that needs the pages' aircraft takes the sequence apart.
//
// The enumerations' names (lower case, hyphenated: the JSON and CSV
// spelling) and their largest enumerator, for checking a decoded value.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <type_traits>

#include "als.h"

namespace als::wire {

template <class S, class F>
constexpr void for_each_field(S& s, F&& f) {
  using T = std::remove_const_t<S>;
  if constexpr (std::is_same_v<T, als_wire_RadarSample>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("measured_at_ns", "ns", s.measured_at_ns);
    f("altitude_m", "m", s.altitude_m);
    f("range_m", "m", s.range_m);
  } else if constexpr (std::is_same_v<T, als_wire_PitchCommand>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("answers_seq", "-", s.answers_seq);
    f("answers_measured_at_ns", "ns", s.answers_measured_at_ns);
    f("pitch_cmd_rad", "rad", s.pitch_cmd_rad);
    f("state", "-", s.state);
    f("reference_m", "m", s.reference_m);
    f("position_m", "m", s.position_m);
    f("error_m", "m", s.error_m);
    f("ze_m", "m", s.ze_m);
    f("error_rate_m_s", "m/s", s.error_rate_m_s);
    f("error_acc_m_s2", "m/s²", s.error_acc_m_s2);
    f("approach_phase", "-", s.approach_phase);
    f("waveoff_reason", "-", s.waveoff_reason);
    f("time_to_go_s", "s", s.time_to_go_s);
  } else if constexpr (std::is_same_v<T, als_wire_LateralSample>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("measured_at_ns", "ns", s.measured_at_ns);
    f("lateral_m", "m", s.lateral_m);
    f("range_m", "m", s.range_m);
  } else if constexpr (std::is_same_v<T, als_wire_BankCommand>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("answers_seq", "-", s.answers_seq);
    f("answers_measured_at_ns", "ns", s.answers_measured_at_ns);
    f("bank_cmd_rad", "rad", s.bank_cmd_rad);
    f("state", "-", s.state);
    f("reference_m", "m", s.reference_m);
    f("position_m", "m", s.position_m);
    f("error_m", "m", s.error_m);
    f("ze_m", "m", s.ze_m);
    f("error_rate_m_s", "m/s", s.error_rate_m_s);
    f("error_acc_m_s2", "m/s²", s.error_acc_m_s2);
  } else if constexpr (std::is_same_v<T, als_wire_ApproachPlan>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("revision", "-", s.revision);
    f("epoch_seq", "-", s.epoch_seq);
    f("kind", "-", s.kind);
    f("start_m", "m", s.start_m);
    f("start_time_s", "s", s.start_time_s);
    f("step_height_m", "m", s.step_height_m);
    f("sine_amplitude_m", "m", s.sine_amplitude_m);
    f("sine_frequency_rad_s", "rad/s", s.sine_frequency_rad_s);
    f("ramp_rate_m_s", "m/s", s.ramp_rate_m_s);
    f("ramp_clamped", "-", s.ramp_clamped);
    f("ramp_end_m", "m", s.ramp_end_m);
    f("lockstep", "-", s.lockstep);
    f("deck_phase_rad", "rad", s.deck_phase_rad);
    f("approach_profile", "-", s.approach_profile);
    f("glide_slope_deg", "deg", s.glide_slope_deg);
    f("aim_point_m", "m", s.aim_point_m);
    f("radar_datum_m", "m", s.radar_datum_m);
    f("geometry_digest", "-", s.geometry_digest);
  } else if constexpr (std::is_same_v<T, als_wire_AircraftStatus>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("state", "-", s.state);
    f("time_in_state_s", "s", s.time_in_state_s);
    f("transitions", "-", s.transitions);
    f("reacquisitions", "-", s.reacquisitions);
    f("samples_received", "-", s.samples_received);
    f("samples_used", "-", s.samples_used);
    f("samples_superseded", "-", s.samples_superseded);
    f("samples_rejected", "-", s.samples_rejected);
    f("samples_by_fate", "-", s.samples_by_fate);
    f("commands_sent", "-", s.commands_sent);
    f("coasted_ticks", "-", s.coasted_ticks);
    f("lost_ticks", "-", s.lost_ticks);
    f("last_seq", "-", s.last_seq);
    f("last_pitch_cmd_rad", "rad", s.last_pitch_cmd_rad);
    f("plan_revision", "-", s.plan_revision);
    f("approach_phase", "-", s.approach_phase);
    f("waveoff_reason", "-", s.waveoff_reason);
    f("time_to_go_s", "s", s.time_to_go_s);
    f("approach_transitions", "-", s.approach_transitions);
    f("waveoffs", "-", s.waveoffs);
    f("uncouples", "-", s.uncouples);
  } else if constexpr (std::is_same_v<T, als_wire_TrackerStatus>) {
    f("tracker_id", "-", s.tracker_id);
    f("page", "-", s.page);
    f("pages", "-", s.pages);
    f("aircraft_total", "-", s.aircraft_total);
    f("stamp_ns", "ns", s.stamp_ns);
    f("ticks", "-", s.ticks);
    f("overruns", "-", s.overruns);
    f("deadline_misses", "-", s.deadline_misses);
    f("samples_received", "-", s.samples_received);
    f("samples_used", "-", s.samples_used);
    f("samples_superseded", "-", s.samples_superseded);
    f("samples_rejected", "-", s.samples_rejected);
    f("aircraft_dropped", "-", s.aircraft_dropped);
    f("tick_compute_p50_ns", "ns", s.tick_compute_p50_ns);
    f("tick_compute_p99_ns", "ns", s.tick_compute_p99_ns);
    f("tick_compute_max_ns", "ns", s.tick_compute_max_ns);
    f("sample_age_p50_ns", "ns", s.sample_age_p50_ns);
    f("sample_age_p99_ns", "ns", s.sample_age_p99_ns);
    f("sample_age_max_ns", "ns", s.sample_age_max_ns);
  } else if constexpr (std::is_same_v<T, als_wire_AircraftTruth>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("time_s", "s", s.time_s);
    f("altitude_m", "m", s.altitude_m);
    f("range_m", "m", s.range_m);
    f("pitch_cmd_rad", "rad", s.pitch_cmd_rad);
    f("round_trip_ns", "ns", s.round_trip_ns);
  } else if constexpr (std::is_same_v<T, als_wire_AircraftAirData>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("time_s", "s", s.time_s);
    f("airspeed_m_s", "m/s", s.airspeed_m_s);
    f("ground_speed_m_s", "m/s", s.ground_speed_m_s);
    f("headwind_m_s", "m/s", s.headwind_m_s);
  } else if constexpr (std::is_same_v<T, als_wire_AircraftReport>) {
    f("aircraft_id", "-", s.aircraft_id);
    f("seq", "-", s.seq);
    f("coupled", "-", s.coupled);
    f("flying_commands", "-", s.flying_commands);
    f("uncouple_reason", "-", s.uncouple_reason);
    f("on_ground", "-", s.on_ground);
    f("commands_received", "-", s.commands_received);
    f("commands_flown", "-", s.commands_flown);
    f("tilts", "-", s.tilts);
    f("touchdown_point_m", "m", s.touchdown_point_m);
    f("touchdown_sink_rate_m_s", "m/s", s.touchdown_sink_rate_m_s);
  } else {
    static_assert(sizeof(T) == 0, "for_each_field: not a wire struct of als.idl");
  }
}

// The enumerations: their names in enumerator order.
inline constexpr std::array<std::string_view, 4> kTrackStateNames{"acquiring", "tracking", "coasting", "lost"};
inline constexpr std::array<std::string_view, 5> kPlanKindNames{"hold", "step", "sine", "ramp", "approach"};
inline constexpr std::array<std::string_view, 8> kApproachPhaseNames{
    "none", "acquired", "ready", "coupled", "command-control", "ten-second", "wave-off", "touchdown"};
inline constexpr std::array<std::string_view, 6> kWaveOffReasonNames{"none",      "altitude-high", "altitude-low",
                                                                      "sink-rate", "uncoupled",     "track-lost"};
inline constexpr std::array<std::string_view, 4> kUncoupleReasonNames{"none", "not-ready", "tilt", "touchdown"};

constexpr const auto& enum_names(als_wire_TrackState) { return kTrackStateNames; }
constexpr const auto& enum_names(als_wire_PlanKind) { return kPlanKindNames; }
constexpr const auto& enum_names(als_wire_ApproachPhase) { return kApproachPhaseNames; }
constexpr const auto& enum_names(als_wire_WaveOffReason) { return kWaveOffReasonNames; }
constexpr const auto& enum_names(als_wire_UncoupleReason) { return kUncoupleReasonNames; }
constexpr std::string_view enum_type_name(als_wire_TrackState) { return "TrackState"; }
constexpr std::string_view enum_type_name(als_wire_PlanKind) { return "PlanKind"; }
constexpr std::string_view enum_type_name(als_wire_ApproachPhase) { return "ApproachPhase"; }
constexpr std::string_view enum_type_name(als_wire_WaveOffReason) { return "WaveOffReason"; }
constexpr std::string_view enum_type_name(als_wire_UncoupleReason) { return "UncoupleReason"; }

//! The largest enumerator of E.
template <class E>
constexpr std::uint32_t max_enumerator() {
  return static_cast<std::uint32_t>(enum_names(E{}).size() - 1);
}
//! An enumerator's name; "unknown" for a value outside the enumeration.
template <class E>
constexpr std::string_view name_of(E e) {
  const auto k = static_cast<std::uint32_t>(e);
  return k <= max_enumerator<E>() ? enum_names(E{})[k] : std::string_view("unknown");
}
//! The enumerator of a name, if any.
template <class E>
constexpr std::optional<E> enumerator_named(std::string_view name) {
  const auto& names = enum_names(E{});
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<E>(k);
  return std::nullopt;
}

}  // namespace als::wire
