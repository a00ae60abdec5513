#include "als/tracker/config.hpp"

namespace als::tracker {
namespace {

ParameterTable<TrackerConfig> make_table() {
  using C = TrackerConfig;
  ParameterTable<C> t;
  runtime::add_node_entries<C>(t, [](C& c) -> runtime::NodeSettings& { return c; },
                               "/metrics (Prometheus), /healthz and /readyz");
  t.add("daemon", "id", "-", "tracker id in the status topic", [](C& c) { return &c.daemon.id; });
  t.add("daemon", "log_level", "-", "trace, debug, info, warn or error", [](C& c) { return &c.daemon.log_level; });
  t.add("daemon", "status_period_s", "s", "status topic and log summary period",
        [](C& c) { return &c.daemon.status_period_s; });
  t.add("daemon", "timing_json", "-", "at exit, write tick compute and sample age percentiles here",
        [](C& c) { return &c.daemon.timing_json; });
  t.add_all<CoreConfig>(core_parameter_table(), [](C& c) -> CoreConfig& { return c; });
  t.applied_on_reload({"daemon.log_level"});
  return t;
}

}  // namespace

const ParameterTable<TrackerConfig>& tracker_parameter_table() {
  static const auto table = make_table();
  return table;
}

void TrackerConfig::finalize() {
  CoreConfig::finalize();
  validate_node();
  validate_section("realtime", [&] {
    // The spin window (spin_s either side of the due time) fits in a period.
    require_closed("spin_s", realtime.spin_s, 0.0, loop.params.ground.dt_s / 4);
  });
  validate_section("daemon", [&] {
    require_one_of("daemon.log_level", daemon.log_level, {"trace", "debug", "info", "warn", "error"});
    require_closed("status_period_s", daemon.status_period_s, 0.01, 3600.0);
    require_closed("id", static_cast<double>(daemon.id), 0.0, 4294967295.0);
  });
}

TrackerConfig load_tracker_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides) {
  TrackerConfig c;
  c.loop.explicitly_set = load_settings(tracker_parameter_table(), c, path, overrides);
  c.finalize();
  return c;
}

}  // namespace als::tracker
