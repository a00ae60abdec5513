#pragma once
// The track settings ([track], [validation]): AircraftTrack's state machine,
// sample checks and gate. One table for the tracker daemon and for the
// offline study that re-runs a recorded approach, so both read the same
// keys the same way.

#include <string>

#include "als/config/parameter_table.hpp"
#include "als/loop/aircraft_track.hpp"

namespace als {

struct TrackConfig {
  //! The track parameters; their control set comes from the loop's
  //! (LoopConfig::loop.ground), see params().
  AircraftTrack::Params track{};
  std::string lost_policy{"hold-decaying"};  //!< "hold-decaying" or "wave-off"
  bool accept_unknown{true};                 //!< false: only aircraft with an approach plan are tracked
  double max_lateral_m{2000.0};              //!< lateral samples farther from the course are out-of-range [m]

  //! The track parameters with the given control set.
  AircraftTrack::Params params(const GroundController::Params& control) const;
  //! The lateral axis's track (the radar's lateral deviation, the bank
  //! command): the same rules, gate and timing with the lateral law as its
  //! control set, and what differs in kind: the deviation bounded by
  //! ±max_lateral_m, wings level as the lost and the wave-off command, and
  //! no frozen check (an aircraft on the centreline with a noise-free radar
  //! reports exactly 0 for as long as it stays there).
  AircraftTrack::Params lateral_params(const GroundController::Params& lateral_control) const;
  //! Sets track.lost_policy from lost_policy and validates both sections;
  //! throws ConfigError naming the key.
  void finalize(const GroundController::Params& control);
};

const ParameterTable<TrackConfig>& track_parameter_table();

}  // namespace als
