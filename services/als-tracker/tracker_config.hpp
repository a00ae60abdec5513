#pragma once
// als-tracker's settings: the loop's parameter set (the same file the sim
// and the study read) plus the daemon's own sections.

#include <cstdint>
#include <string>

#include "als/config/config.hpp"
#include "realtime.hpp"
#include "runtime.hpp"

namespace als::tracker {

struct TrackerConfig {
  LoopConfig loop{};
  runtime::DdsSettings dds{};
  runtime::RealtimeSettings realtime{};
  struct Daemon {
    std::uint64_t id{1};                 //!< tracker_id in the status topic
    std::string log_level{"info"};       //!< trace, debug, info, warn, error
    double status_period_s{1.0};         //!< status topic and log summary period [s]
    std::string timing_json{};           //!< at exit, write the timing figures here ("": don't)
  } daemon{};
  struct Timing {
    bool coast_enabled{true};            //!< a late sample releases a coasting tick
    double coast_margin_s{0.025};        //!< deadline = previous tick + Δt + margin [s]
    double drop_after_s{2.0};            //!< drop a track silent this long [s]
  } timing{};
  struct Validation {
    double min_altitude_m{-500.0};       //!< lowest plausible altitude [m]
    double max_altitude_m{20000.0};      //!< highest plausible altitude [m]
    double max_range_m{1.0e6};           //!< farthest plausible range [m]
  } validation{};

  //! Validates every section; throws ConfigError naming the key.
  void finalize();
};

const ParameterTable<TrackerConfig>& tracker_parameter_table();

TrackerConfig load_tracker_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides);

}  // namespace als::tracker
