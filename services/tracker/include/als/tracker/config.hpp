#pragma once
// als-tracker's settings: the loop's parameter set (the same file the sim
// and the study read) plus the daemon's own sections.

#include <cstdint>
#include <string>

#include "als/config/approach_config.hpp"
#include "als/config/config.hpp"
#include "als/config/track_config.hpp"
#include "als/loop/aircraft_track.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/http_settings.hpp"
#include "als/runtime/realtime.hpp"

namespace als::tracker {

//! The track state machine, the sample checks and the gate come from
//! TrackConfig (track, lost_policy, accept_unknown; its control set is
//! loop.ground).
struct TrackerConfig : TrackConfig {
  LoopConfig loop{};
  ApproachConfig approach{};  //!< PLAN_APPROACH: the geometry, guidance and wave-off limits
  runtime::DdsSettings dds{};
  runtime::ShardSettings shard{};  //!< the shard served: its partition's samples, plans, reports and commands only
  runtime::SecuritySettings security{runtime::SecuritySettings::of("tracker-primary")};
  runtime::RealtimeSettings realtime{};
  runtime::HttpSettings http{};  //!< /metrics, /healthz, /readyz (operator_endpoints.hpp)
  struct Daemon {
    std::uint64_t id{1};                 //!< tracker_id in the status topic
    std::string log_level{"info"};       //!< trace, debug, info, warn, error
    double status_period_s{1.0};         //!< status topic and log summary period [s]
    std::string timing_json{};           //!< at exit, write the timing figures here ("": don't)
  } daemon{};
  struct Tables {
    std::uint64_t max_aircraft{1024};    //!< live tracks and approach plans at once
    std::uint64_t max_ledgers{4096};     //!< aircraft ids accounted for separately (≥ max_aircraft)
  } tables{};
  struct Timing {
    bool coast_enabled{true};            //!< a late sample releases a coasting tick
    double coast_margin_s{0.025};        //!< deadline = previous tick + Δt + margin [s]
  } timing{};

  //! The track parameters with the loop's control set.
  AircraftTrack::Params track_params() const;

  //! Validates every section; throws ConfigError naming the key.
  void finalize();
};

const ParameterTable<TrackerConfig>& tracker_parameter_table();

TrackerConfig load_tracker_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides);

}  // namespace als::tracker
