#pragma once
// The approach settings ([approach], [waveoff], [montecarlo],
// [certification]): the geometry, the guidance and wave-off limits, what a
// Monte-Carlo campaign disperses and the limits its touchdowns are judged
// by. approach.profile picks the defaults of every other key (runway or
// carrier); a key set in a file or with --set keeps its value.

#include <set>
#include <string>
#include <string_view>

#include "als/approach/campaign.hpp"
#include "als/config/config.hpp"
#include "als/config/parameter_table.hpp"

namespace als {

//! The runway flare of an approach flown by an airframe model (aircraft.model
//! not "paper"), unless approach.flare_height_m / touchdown_sink_rate_m_s are set.
inline constexpr double kAirframeFlareHeight_m = 25.0;
inline constexpr double kAirframeFlareSinkRate_m_s = 1.2;

struct ApproachConfig {
  std::string profile{"runway"};      //!< "runway" or "carrier"
  ApproachGuidanceParams guidance{};  //!< geometry, range filter, deck-motion compensation, wave-off
  AircraftCouplerParams coupler{};
  double airspeed_m_s{70.0};          //!< [m/s]
  double start_to_aim_m{4200.0};      //!< lock-on distance to the aim point [m]
  double max_duration_s{300.0};       //!< [s]
  //! Fly the lateral axis as well (offline: als-study montecarlo and the
  //! approach cost; the daemon and the simulator fly the pitch axis).
  bool lateral{false};
  CampaignParams campaign{};
  std::string campaign_wind{"headwind"};  //!< montecarlo.wind: "headwind" or "speed-direction"
  std::set<std::string> explicitly_set{};

  //! The defaults of a profile ("runway" or "carrier").
  static ApproachConfig defaults(const std::string& profile);

  //! Applies the profile's defaults to every key not explicitly set, then
  //! the derived ones (Δt, the nominal ground speed, the carrier's aim point
  //! and limits from its wires; with an airframe its trim airspeed and the
  //! airframe models' flare), and validates; throws ConfigError naming
  //! the key.
  void finalize(const LoopConfig& loop);

  //! The flight every approach of a campaign shares: the loop's control law
  //! and disturbances (turbulence and radar noise on), this approach.
  ApproachFlightParams flight(const LoopConfig& loop) const;
};

const ParameterTable<ApproachConfig>& approach_parameter_table();

}  // namespace als
