#pragma once
// What TrackerCore needs of a configuration, and nothing of DDS: the track's
// parameters (with the loop's control set and Δt), the approach guidance, the
// deadline rule and the tables. The daemon's TrackerConfig makes one
// (core_settings()); the offline re-run of a recording makes the same one.

#include <cstddef>

#include "als/approach/approach_guidance.hpp"
#include "als/loop/aircraft_track.hpp"

namespace als::tracker {

struct CoreSettings {
  AircraftTrack::Params track{};          //!< Δt is track.control.dt_s, the radar's period
  ApproachGuidanceParams approach{};      //!< PLAN_APPROACH: geometry, guidance, wave-off limits
  bool accept_unknown{true};              //!< a sample of an aircraft without a plan may start a track
  bool coast_enabled{true};               //!< a late sample releases a coasting tick on its deadline
  double coast_margin_s{0.025};           //!< deadline = previous tick + Δt + margin [s]
  std::size_t max_aircraft{1024};         //!< live tracks and approach plans at once
  std::size_t max_ledgers{4096};          //!< aircraft ids accounted for separately (≥ max_aircraft)

  double dt_s() const noexcept { return track.control.dt_s; }
};

}  // namespace als::tracker
