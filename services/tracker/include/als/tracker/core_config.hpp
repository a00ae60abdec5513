#pragma once
// The tracker core's sections of the configuration, loadable without DDS:
// the loop's parameter set (the file the sim and the study read), the track,
// the approach, the tables and the deadline rule. The daemon's TrackerConfig
// adds its DDS, security, real-time, HTTP and daemon sections to these; the
// offline re-run of a recording (als-study recording) reads these alone, with
// the same keys.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "als/config/approach_config.hpp"
#include "als/config/config.hpp"
#include "als/config/parameter_table.hpp"
#include "als/config/track_config.hpp"
#include "als/tracker/core_settings.hpp"

namespace als::tracker {

//! The track state machine, the sample checks and the gate come from
//! TrackConfig (track, lost_policy, accept_unknown; its control set is
//! loop.ground).
struct CoreConfig : TrackConfig {
  LoopConfig loop{};
  ApproachConfig approach{};  //!< PLAN_APPROACH: the geometry, guidance and wave-off limits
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
  //! The lateral axis's track parameters (TrackConfig::lateral_params with
  //! the loop's lateral law).
  AircraftTrack::Params lateral_track_params() const;
  //! What the core takes of it: the pitch axis's core, and the lateral
  //! axis's (the same tables and timing, its own track parameters).
  CoreSettings core_settings() const;
  CoreSettings lateral_core_settings() const;

  //! Validates these sections; throws ConfigError naming the key.
  void finalize();
};

const ParameterTable<CoreConfig>& core_parameter_table();

//! From a TOML file (or none) and section.key=value overrides, finalized.
CoreConfig load_core_config(const std::optional<std::string>& path, const std::vector<std::string>& overrides);

}  // namespace als::tracker
