#include "als/tracker/core_config.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als::tracker {
namespace {

ParameterTable<CoreConfig> make_table() {
  using C = CoreConfig;
  ParameterTable<C> t;
  t.add_all<LoopConfig>(loop_parameter_table(), [](C& c) -> LoopConfig& { return c.loop; });
  t.add("tables", "max_aircraft", "-", "live tracks and approach plans at once (the tables are allocated at start)",
        [](C& c) { return &c.tables.max_aircraft; });
  t.add("tables", "max_ledgers", "-", "aircraft ids accounted for separately, at least max_aircraft",
        [](C& c) { return &c.tables.max_ledgers; });
  t.add("timing", "coast_enabled", "-", "a sample later than its deadline releases a coasting tick",
        [](C& c) { return &c.timing.coast_enabled; });
  t.add("timing", "coast_margin_s", "s", "deadline = previous tick + Δt + this margin",
        [](C& c) { return &c.timing.coast_margin_s; });
  t.add_all<TrackConfig>(track_parameter_table(), [](C& c) -> TrackConfig& { return c; });
  t.add_all<ApproachConfig>(approach_parameter_table(), [](C& c) -> ApproachConfig& { return c.approach; });
  // A reload hands track_params() and lateral_track_params() to the two
  // cores' set_pending_params (new tracks take them); everything else takes a restart. [aircraft] is the
  // onboard model's unless [onboard_model] is set (aircraft.model is the
  // simulator's: the tracker flies no aircraft). A unit test
  // (TrackerConfig.WhatAReloadAppliesIsWhatTheTableMarks) checks each mark
  // against what track_params() takes, key by key.
  t.applied_on_reload({"aircraft", "tracker", "controller", "noise_filter", "onboard_model", "track", "validation",
                       "lateral"})
      .takes_restart({"track.expire_after_s", "validation.accept_unknown", "aircraft.model", "lateral.roll_lag_s",
                      "lateral.airspeed_m_s"});
  return t;
}

}  // namespace

const ParameterTable<CoreConfig>& core_parameter_table() {
  static const auto table = make_table();
  return table;
}

AircraftTrack::Params CoreConfig::track_params() const { return params(loop.params.ground); }

AircraftTrack::Params CoreConfig::lateral_track_params() const { return lateral_params(loop.params.lateral()); }

CoreSettings CoreConfig::lateral_core_settings() const {
  CoreSettings s = core_settings();
  s.track = lateral_track_params();
  return s;
}

CoreSettings CoreConfig::core_settings() const {
  CoreSettings s;
  s.track = track_params();
  s.approach = approach.guidance;
  s.accept_unknown = accept_unknown;
  s.coast_enabled = timing.coast_enabled;
  s.coast_margin_s = timing.coast_margin_s;
  s.max_aircraft = static_cast<std::size_t>(tables.max_aircraft);
  s.max_ledgers = static_cast<std::size_t>(tables.max_ledgers);
  return s;
}

void CoreConfig::finalize() {
  loop.finalize();
  validate_section("tables", [&] {
    require_closed("max_aircraft", static_cast<double>(tables.max_aircraft), 1.0, 65536.0);
    require_closed("max_ledgers", static_cast<double>(tables.max_ledgers), static_cast<double>(tables.max_aircraft),
                   1048576.0);
  });
  validate_section("timing", [&] { require_closed("coast_margin_s", timing.coast_margin_s, 0.0, 10.0); });
  TrackConfig::finalize(loop.params.ground);
  approach.explicitly_set = loop.explicitly_set;
  approach.finalize(loop);
  validate_section("lateral", [&] { lateral_track_params().validate(); });
}

CoreConfig load_core_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides) {
  CoreConfig c;
  c.loop.explicitly_set = load_settings(core_parameter_table(), c, path, overrides);
  c.finalize();
  return c;
}

}  // namespace als::tracker
