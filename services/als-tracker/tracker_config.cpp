#include "tracker_config.hpp"

namespace als::tracker {
namespace {

ParameterTable<TrackerConfig> make_table() {
  using C = TrackerConfig;
  ParameterTable<C> t;
  t.add_all<LoopConfig>(loop_parameter_table(), [](C& c) -> LoopConfig& { return c.loop; });
  runtime::add_dds_entries<C>(t, [](C& c) -> runtime::DdsSettings& { return c.dds; });
  runtime::add_realtime_entries<C>(t, [](C& c) -> runtime::RealtimeSettings& { return c.realtime; });
  t.add("daemon", "id", "-", "tracker id in the status topic", [](C& c) { return &c.daemon.id; });
  t.add("daemon", "log_level", "-", "trace, debug, info, warn or error", [](C& c) { return &c.daemon.log_level; });
  t.add("daemon", "status_period_s", "s", "status topic and log summary period",
        [](C& c) { return &c.daemon.status_period_s; });
  t.add("daemon", "timing_json", "-", "at exit, write tick compute and sample age percentiles here",
        [](C& c) { return &c.daemon.timing_json; });
  t.add("timing", "coast_enabled", "-", "a sample later than its deadline releases a coasting tick",
        [](C& c) { return &c.timing.coast_enabled; });
  t.add("timing", "coast_margin_s", "s", "deadline = previous tick + Δt + this margin",
        [](C& c) { return &c.timing.coast_margin_s; });
  t.add("timing", "drop_after_s", "s", "drop a track silent this long", [](C& c) { return &c.timing.drop_after_s; });
  t.add("validation", "min_altitude_m", "m", "samples below are rejected",
        [](C& c) { return &c.validation.min_altitude_m; });
  t.add("validation", "max_altitude_m", "m", "samples above are rejected",
        [](C& c) { return &c.validation.max_altitude_m; });
  t.add("validation", "max_range_m", "m", "samples farther are rejected",
        [](C& c) { return &c.validation.max_range_m; });
  return t;
}

}  // namespace

const ParameterTable<TrackerConfig>& tracker_parameter_table() {
  static const auto table = make_table();
  return table;
}

void TrackerConfig::finalize() {
  loop.finalize();
  validate_section("dds", [&] { dds.validate(); });
  validate_section("realtime", [&] { realtime.validate(); });
  validate_section("daemon", [&] {
    if (daemon.log_level != "trace" && daemon.log_level != "debug" && daemon.log_level != "info" &&
        daemon.log_level != "warn" && daemon.log_level != "error")
      throw ConfigError("daemon.log_level = \"" + daemon.log_level + "\": expected trace, debug, info, warn or error");
    require_closed("status_period_s", daemon.status_period_s, 0.01, 3600.0);
    require_closed("id", static_cast<double>(daemon.id), 0.0, 4294967295.0);
  });
  validate_section("timing", [&] {
    require_closed("coast_margin_s", timing.coast_margin_s, 0.0, 10.0);
    require_closed("drop_after_s", timing.drop_after_s, 2.0 * loop.loop.ground.dt_s, 3600.0);
  });
  validate_section("validation", [&] {
    require_closed("min_altitude_m", validation.min_altitude_m, -1e4, 1e5);
    require_closed("max_altitude_m", validation.max_altitude_m, validation.min_altitude_m, 1e5);
    require_open_closed("max_range_m", validation.max_range_m, 0.0, 1e8);
  });
}

TrackerConfig load_tracker_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides) {
  TrackerConfig c;
  c.loop.explicitly_set = load_settings(tracker_parameter_table(), c, path, overrides);
  c.finalize();
  return c;
}

}  // namespace als::tracker
