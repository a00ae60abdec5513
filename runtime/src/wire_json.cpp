#include "als/runtime/wire_json.hpp"

#include <string>

#include "als/approach/approach_guidance.hpp"
#include "als/runtime/wire_plan.hpp"
#include "als/loop/aircraft_track.hpp"

namespace als::runtime {

using nlohmann::json;

const char* state_name(als_wire_TrackState s) noexcept {
  switch (s) {
    case als_wire_TRACK_ACQUIRING: return "acquiring";
    case als_wire_TRACK_TRACKING: return "tracking";
    case als_wire_TRACK_COASTING: return "coasting";
    case als_wire_TRACK_LOST: return "lost";
  }
  return "unknown";
}

const char* plan_kind_name(als_wire_PlanKind k) noexcept {
  switch (k) {
    case als_wire_PLAN_HOLD: return "hold";
    case als_wire_PLAN_STEP: return "step";
    case als_wire_PLAN_SINE: return "sine";
    case als_wire_PLAN_RAMP: return "ramp";
    case als_wire_PLAN_APPROACH: return "approach";
  }
  return "unknown";
}

std::string phase_name(als_wire_ApproachPhase p) {
  const auto phase = phase_from_wire(p);
  return phase ? std::string(to_string(*phase)) : std::string("none");
}

std::string waveoff_name(als_wire_WaveOffReason r) {
  if (r > als_wire_WAVEOFF_TRACK_LOST) return "unknown";
  return std::string(to_string(static_cast<WaveOffReason>(r)));
}

json to_json(const als_wire_RadarSample& s) {
  return {{"aircraft_id", s.aircraft_id}, {"seq", s.seq}, {"measured_at_ns", s.measured_at_ns},
          {"altitude_m", s.altitude_m}, {"range_m", s.range_m}};
}

json to_json(const als_wire_PitchCommand& c) {
  return {{"aircraft_id", c.aircraft_id}, {"seq", c.seq}, {"answers_seq", c.answers_seq},
          {"answers_measured_at_ns", c.answers_measured_at_ns}, {"pitch_cmd_rad", c.pitch_cmd_rad},
          {"state", state_name(c.state)}, {"reference_m", c.reference_m}, {"position_m", c.position_m},
          {"error_m", c.error_m}, {"ze_m", c.ze_m}, {"error_rate_m_s", c.error_rate_m_s},
          {"error_acc_m_s2", c.error_acc_m_s2}, {"approach_phase", phase_name(c.approach_phase)},
          {"waveoff_reason", waveoff_name(c.waveoff_reason)}, {"time_to_go_s", c.time_to_go_s}};
}

json to_json(const als_wire_ApproachPlan& p) {
  return {{"aircraft_id", p.aircraft_id}, {"revision", p.revision}, {"epoch_seq", p.epoch_seq},
          {"kind", plan_kind_name(p.kind)}, {"start_m", p.start_m}, {"start_time_s", p.start_time_s},
          {"step_height_m", p.step_height_m}, {"sine_amplitude_m", p.sine_amplitude_m},
          {"sine_frequency_rad_s", p.sine_frequency_rad_s}, {"ramp_rate_m_s", p.ramp_rate_m_s},
          {"ramp_clamped", p.ramp_clamped}, {"ramp_end_m", p.ramp_end_m}, {"lockstep", p.lockstep},
          {"deck_phase_rad", p.deck_phase_rad}, {"approach_profile", p.approach_profile},
          {"glide_slope_deg", p.glide_slope_deg}, {"aim_point_m", p.aim_point_m}, {"radar_datum_m", p.radar_datum_m},
          {"geometry_digest", p.geometry_digest}};
}

json to_json(const als_wire_TrackerStatus& s) {
  json j = {{"tracker_id", s.tracker_id},
            {"page", s.page},
            {"pages", s.pages},
            {"aircraft_total", s.aircraft_total},
            {"stamp_ns", s.stamp_ns},
            {"ticks", s.ticks},
            {"overruns", s.overruns},
            {"deadline_misses", s.deadline_misses},
            {"samples_received", s.samples_received},
            {"samples_used", s.samples_used},
            {"samples_superseded", s.samples_superseded},
            {"samples_rejected", s.samples_rejected},
            {"aircraft_dropped", s.aircraft_dropped},
            {"tick_compute_ns",
             {{"p50", s.tick_compute_p50_ns}, {"p99", s.tick_compute_p99_ns}, {"max", s.tick_compute_max_ns}}},
            {"sample_age_ns", {{"p50", s.sample_age_p50_ns}, {"p99", s.sample_age_p99_ns}, {"max", s.sample_age_max_ns}}},
            {"aircraft", json::array()}};
  for (std::uint32_t i = 0; i < s.aircraft._length; ++i) {
    const auto& a = s.aircraft._buffer[i];
    json fates;
    for (std::size_t k = 0; k < kSampleFates; ++k)
      fates[std::string(to_string(static_cast<SampleFate>(k)))] = a.samples_by_fate[k];
    j["aircraft"].push_back({{"aircraft_id", a.aircraft_id}, {"state", state_name(a.state)},
                             {"time_in_state_s", a.time_in_state_s}, {"transitions", a.transitions},
                             {"reacquisitions", a.reacquisitions}, {"samples_received", a.samples_received},
                             {"samples_used", a.samples_used}, {"samples_superseded", a.samples_superseded},
                             {"samples_rejected", a.samples_rejected}, {"samples_by_fate", fates},
                             {"commands_sent", a.commands_sent}, {"coasted_ticks", a.coasted_ticks},
                             {"lost_ticks", a.lost_ticks}, {"last_seq", a.last_seq},
                             {"last_pitch_cmd_rad", a.last_pitch_cmd_rad}, {"plan_revision", a.plan_revision},
                             {"approach_phase", phase_name(a.approach_phase)},
                             {"waveoff_reason", waveoff_name(a.waveoff_reason)}, {"time_to_go_s", a.time_to_go_s},
                             {"approach_transitions", a.approach_transitions}, {"waveoffs", a.waveoffs},
                             {"uncouples", a.uncouples}});
  }
  return j;
}

std::optional<json> StatusAssembler::add(const als_wire_TrackerStatus& page) {
  if (page.pages == 0 || page.page >= page.pages) return std::nullopt;  // not a page of any publication
  Partial& p = trackers_[page.tracker_id];
  if (p.pages.empty() || p.stamp_ns != page.stamp_ns || p.pages.size() != page.pages) {
    p.stamp_ns = page.stamp_ns;
    p.pages.assign(page.pages, json());
    p.have = 0;
  }
  if (!p.pages[page.page].is_null()) return std::nullopt;  // a re-delivery
  p.pages[page.page] = to_json(page);
  if (++p.have < p.pages.size()) return std::nullopt;
  json whole = std::move(p.pages[0]);
  whole.erase("page");
  for (std::size_t k = 1; k < p.pages.size(); ++k)
    for (auto& a : p.pages[k]["aircraft"]) whole["aircraft"].push_back(std::move(a));
  p.pages.clear();
  return whole;
}

json to_json(const als_wire_AircraftTruth& t) {
  return {{"aircraft_id", t.aircraft_id}, {"seq", t.seq}, {"time_s", t.time_s}, {"altitude_m", t.altitude_m},
          {"range_m", t.range_m}, {"pitch_cmd_rad", t.pitch_cmd_rad}, {"round_trip_ns", t.round_trip_ns}};
}

namespace {

json object_schema(const char* title, std::initializer_list<std::pair<const char*, json>> properties) {
  json props = json::object();
  json required = json::array();
  for (const auto& [name, type] : properties) {
    props[name] = type;
    required.push_back(name);
  }
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", title},
          {"type", "object"},
          {"properties", props},
          {"required", required}};
}

json number(const char* unit) { return {{"type", "number"}, {"description", std::string("[") + unit + "]"}}; }
json integer() { return {{"type", "integer"}}; }
json one_of(std::initializer_list<const char*> values) {
  json e = json::array();
  for (const char* v : values) e.push_back(v);
  return {{"type", "string"}, {"enum", e}};
}
json states() { return one_of({"acquiring", "tracking", "coasting", "lost"}); }
json phases() {
  return one_of({"none", "acquired", "ready", "coupled", "command-control", "ten-second", "wave-off", "touchdown"});
}
json waveoff_reasons() {
  return one_of({"none", "altitude-high", "altitude-low", "sink-rate", "uncoupled", "track-lost", "unknown"});
}

}  // namespace

json radar_sample_schema() {
  return object_schema("als.wire.RadarSample", {{"aircraft_id", integer()}, {"seq", integer()},
                                                {"measured_at_ns", integer()}, {"altitude_m", number("m")},
                                                {"range_m", number("m")}});
}

json pitch_command_schema() {
  return object_schema("als.wire.PitchCommand",
                       {{"aircraft_id", integer()}, {"seq", integer()}, {"answers_seq", integer()},
                        {"answers_measured_at_ns", integer()}, {"pitch_cmd_rad", number("rad")}, {"state", states()},
                        {"reference_m", number("m")}, {"position_m", number("m")}, {"error_m", number("m")},
                        {"ze_m", number("m")}, {"error_rate_m_s", number("m/s")}, {"error_acc_m_s2", number("m/s²")},
                        {"approach_phase", phases()}, {"waveoff_reason", waveoff_reasons()},
                        {"time_to_go_s", number("s")}});
}

json approach_plan_schema() {
  return object_schema("als.wire.ApproachPlan",
                       {{"aircraft_id", integer()}, {"revision", integer()}, {"epoch_seq", integer()},
                        {"kind", one_of({"hold", "step", "sine", "ramp", "approach"})}, {"start_m", number("m")},
                        {"start_time_s", number("s")}, {"step_height_m", number("m")},
                        {"sine_amplitude_m", number("m")}, {"sine_frequency_rad_s", number("rad/s")},
                        {"ramp_rate_m_s", number("m/s")}, {"ramp_clamped", {{"type", "boolean"}}},
                        {"ramp_end_m", number("m")}, {"lockstep", {{"type", "boolean"}}},
                        {"deck_phase_rad", number("rad")}, {"approach_profile", integer()},
                        {"glide_slope_deg", number("deg")}, {"aim_point_m", number("m")},
                        {"radar_datum_m", number("m")}, {"geometry_digest", integer()}});
}

json tracker_status_schema() {
  const json percentiles = {{"type", "object"},
                            {"properties", {{"p50", integer()}, {"p99", integer()}, {"max", integer()}}}};
  json aircraft = object_schema(
      "als.wire.AircraftStatus",
      {{"aircraft_id", integer()}, {"state", states()}, {"time_in_state_s", number("s")}, {"transitions", integer()},
       {"reacquisitions", integer()}, {"samples_received", integer()}, {"samples_used", integer()},
       {"samples_superseded", integer()}, {"samples_rejected", integer()},
       {"samples_by_fate", {{"type", "object"}, {"additionalProperties", integer()}}}, {"commands_sent", integer()},
       {"coasted_ticks", integer()}, {"lost_ticks", integer()}, {"last_seq", integer()},
       {"last_pitch_cmd_rad", number("rad")}, {"plan_revision", integer()}, {"approach_phase", phases()},
       {"waveoff_reason", waveoff_reasons()}, {"time_to_go_s", number("s")}, {"approach_transitions", integer()},
       {"waveoffs", integer()}, {"uncouples", integer()}});
  aircraft.erase("$schema");
  return object_schema("als.wire.TrackerStatus",
                       {{"tracker_id", integer()}, {"page", integer()}, {"pages", integer()},
                        {"aircraft_total", integer()}, {"stamp_ns", integer()}, {"ticks", integer()},
                        {"overruns", integer()}, {"deadline_misses", integer()}, {"samples_received", integer()},
                        {"samples_used", integer()}, {"samples_superseded", integer()},
                        {"samples_rejected", integer()}, {"aircraft_dropped", integer()},
                        {"tick_compute_ns", percentiles}, {"sample_age_ns", percentiles},
                        {"aircraft", {{"type", "array"}, {"items", aircraft}}}});
}

json aircraft_truth_schema() {
  return object_schema("als.wire.AircraftTruth",
                       {{"aircraft_id", integer()}, {"seq", integer()}, {"time_s", number("s")},
                        {"altitude_m", number("m")}, {"range_m", number("m")}, {"pitch_cmd_rad", number("rad")},
                        {"round_trip_ns", integer()}});
}

}  // namespace als::runtime
