#pragma once
// als-tracker's settings: the core's sections (core_config.hpp: the loop's
// parameter set, the track, the approach, the tables, the deadline rule) plus
// the node's (runtime/node_settings.hpp: DDS, shard, security, real time,
// HTTP) and the daemon's own.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "als/runtime/node_settings.hpp"
#include "als/tracker/core_config.hpp"

namespace als::tracker {

//! The node's sections: shard, the shard served (its partition's samples,
//! plans, reports and commands only); http, /metrics, /healthz and /readyz
//! (operator_endpoints.hpp).
struct TrackerConfig : CoreConfig, runtime::NodeSettings {
  TrackerConfig() { security = runtime::SecuritySettings::of("tracker-primary"); }
  struct Daemon {
    std::uint64_t id{1};                 //!< tracker_id in the status topic
    std::string log_level{"info"};       //!< trace, debug, info, warn, error
    double status_period_s{1.0};         //!< status topic and log summary period [s]
    std::string timing_json{};           //!< at exit, write the timing figures here ("": don't)
  } daemon{};

  //! Validates every section; throws ConfigError naming the key.
  void finalize();
};

const ParameterTable<TrackerConfig>& tracker_parameter_table();

TrackerConfig load_tracker_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides);

}  // namespace als::tracker
