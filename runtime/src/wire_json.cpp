#include "als/runtime/wire_json.hpp"

#include <string>
#include <type_traits>

#include "als/loop/aircraft_track.hpp"
#include "als_dds/wire_fields.hpp"

namespace als::runtime {

using nlohmann::json;

const char* state_name(als_wire_TrackState s) noexcept { return wire::name_of(s).data(); }
const char* plan_kind_name(als_wire_PlanKind k) noexcept { return wire::name_of(k).data(); }

namespace {

// A member as JSON: an enumerator by its name, an array as an array.
template <class T>
json value_of(const T& v) {
  if constexpr (std::is_enum_v<T>) return std::string(wire::name_of(v));
  else if constexpr (std::is_array_v<T>) {
    json a = json::array();
    for (const auto& e : v) a.push_back(value_of(e));
    return a;
  } else return v;
}

// Every member of a wire struct, by its als.idl name.
template <class S>
json fields_json(const S& s) {
  json j = json::object();
  wire::for_each_field(s, [&](const char* name, const char*, const auto& v) { j[name] = value_of(v); });
  return j;
}

// The presentation of a status: the percentiles as objects, the fates by name.
void group_percentiles(json& j, const char* prefix) {
  const std::string p(prefix);
  json g = json::object();
  for (const char* q : {"p50", "p99", "max"}) {
    const std::string flat = p + "_" + q + "_ns";
    g[q] = j[flat];
    j.erase(flat);
  }
  j[p + "_ns"] = std::move(g);
}

json aircraft_status_json(const als_wire_AircraftStatus& a) {
  json j = fields_json(a);
  json fates = json::object();
  for (std::size_t k = 0; k < kSampleFates; ++k)
    fates[std::string(to_string(static_cast<SampleFate>(k)))] = a.samples_by_fate[k];
  j["samples_by_fate"] = std::move(fates);
  return j;
}

}  // namespace

json to_json(const als_wire_RadarSample& s) { return fields_json(s); }
json to_json(const als_wire_PitchCommand& c) { return fields_json(c); }
json to_json(const als_wire_ApproachPlan& p) { return fields_json(p); }
json to_json(const als_wire_AircraftTruth& t) { return fields_json(t); }
json to_json(const als_wire_AircraftAirData& a) { return fields_json(a); }
json to_json(const als_wire_LateralSample& s) { return fields_json(s); }
json to_json(const als_wire_BankCommand& c) { return fields_json(c); }
json to_json(const als_wire_AircraftReport& r) { return fields_json(r); }

json to_json(const als_wire_TrackerStatus& s) {
  json j = fields_json(s);
  group_percentiles(j, "tick_compute");
  group_percentiles(j, "sample_age");
  j["aircraft"] = json::array();
  for (std::uint32_t i = 0; i < s.aircraft._length; ++i) j["aircraft"].push_back(aircraft_status_json(s.aircraft._buffer[i]));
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

namespace {

// The schema of a member: its JSON type, an enumeration's names, the unit.
template <class T>
json schema_of(const T& v, const char* unit) {
  if constexpr (std::is_enum_v<T>) {
    json names = json::array();
    for (const auto n : wire::enum_names(v)) names.push_back(std::string(n));
    return {{"type", "string"}, {"enum", names}};
  } else if constexpr (std::is_same_v<T, bool>) {
    return {{"type", "boolean"}};
  } else if constexpr (std::is_array_v<T>) {
    return {{"type", "array"}, {"items", schema_of(v[0], unit)}};
  } else if constexpr (std::is_integral_v<T>) {
    return {{"type", "integer"}};
  } else {
    return {{"type", "number"}, {"description", std::string("[") + unit + "]"}};
  }
}

template <class S>
json fields_schema(const char* title) {
  const S s{};
  json props = json::object();
  json required = json::array();
  wire::for_each_field(s, [&](const char* name, const char* unit, const auto& v) {
    props[name] = schema_of(v, unit);
    required.push_back(name);
  });
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", title},
          {"type", "object"},
          {"properties", props},
          {"required", required}};
}

void group_percentiles_schema(json& schema, const char* prefix) {
  const std::string p(prefix);
  json& props = schema["properties"];
  json& required = schema["required"];
  json g = {{"type", "object"}, {"properties", json::object()}};
  for (const char* q : {"p50", "p99", "max"}) {
    const std::string flat = p + "_" + q + "_ns";
    g["properties"][q] = props[flat];
    props.erase(flat);
    for (auto it = required.begin(); it != required.end(); ++it)
      if (*it == flat) {
        required.erase(it);
        break;
      }
  }
  props[p + "_ns"] = std::move(g);
  required.push_back(p + "_ns");
}

}  // namespace

json radar_sample_schema() { return fields_schema<als_wire_RadarSample>("als.wire.RadarSample"); }
json pitch_command_schema() { return fields_schema<als_wire_PitchCommand>("als.wire.PitchCommand"); }
json approach_plan_schema() { return fields_schema<als_wire_ApproachPlan>("als.wire.ApproachPlan"); }
json aircraft_truth_schema() { return fields_schema<als_wire_AircraftTruth>("als.wire.AircraftTruth"); }
json aircraft_air_data_schema() { return fields_schema<als_wire_AircraftAirData>("als.wire.AircraftAirData"); }
json lateral_sample_schema() { return fields_schema<als_wire_LateralSample>("als.wire.LateralSample"); }
json bank_command_schema() { return fields_schema<als_wire_BankCommand>("als.wire.BankCommand"); }
json aircraft_report_schema() { return fields_schema<als_wire_AircraftReport>("als.wire.AircraftReport"); }

json tracker_status_schema() {
  json aircraft = fields_schema<als_wire_AircraftStatus>("als.wire.AircraftStatus");
  aircraft.erase("$schema");
  aircraft["properties"]["samples_by_fate"] = {{"type", "object"}, {"additionalProperties", {{"type", "integer"}}}};
  json s = fields_schema<als_wire_TrackerStatus>("als.wire.TrackerStatus");
  group_percentiles_schema(s, "tick_compute");
  group_percentiles_schema(s, "sample_age");
  s["properties"]["aircraft"] = {{"type", "array"}, {"items", aircraft}};
  s["required"].push_back("aircraft");
  return s;
}

}  // namespace als::runtime
