#pragma once
// What a simulator run measured: per aircraft the command account, round
// trips, the injected faults and the tracking cost; the run's own timing.
// One struct, printed for a person and written as JSON for a test.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "als/approach/approach_flight.hpp"
#include "als/loop/radar_faults.hpp"
#include "als/runtime/latency.hpp"
#include "als/sim/config.hpp"

namespace als::sim {

//! The glide scenario's runway: where the aircraft met it.
struct GroundContact {
  double time_s{0.0};         //!< the crossing of the runway's height, between two samples [s]
  double sink_rate_m_s{0.0};  //!< −ż at the sample after it [m/s]
};

struct AircraftSummary {
  std::uint32_t aircraft_id{0};
  std::uint64_t on_time{0}, late{0}, coasting{0}, stale{0}, injected_nonfinite{0}, missing{0}, lost{0};
  std::uint64_t radar_messages_sent{0}, nonfinite_messages{0}, outlier_messages{0}, finite_duplicates{0};
  std::uint64_t bad_samples_used{0}, tracker_writers_seen{0};
  double max_command_gap_s{0.0};
  RadarFaults::Record faults{};
  bool left_tracking{false};
  std::array<std::uint64_t, 4> commands_by_state{};  //!< acquiring, tracking, coasting, lost
  runtime::Percentiles round_trip{};
  double final_altitude_m{0.0}, final_reference_m{0.0};
  struct Step {
    double overshoot_pct, rise_10_90_s, settling_5pct_s;
  };
  std::optional<Step> step;       //!< the step scenario's figures
  double tracking_cost_m2s{0.0};  //!< ∫ (r − z)² dt: eq 12 when r = 0, eq 13 for a unit step
  //! The approach scenario: how it ended, and its draw.
  std::optional<ApproachOutcome> approach;
  ApproachRun run{};
  std::uint64_t tilts{0};           //!< the aircraft disconnected on a stale data link
  //! The lateral axis (approach.lateral): its bank commands' account.
  struct Bank {
    std::uint64_t on_time{0}, late{0}, coasting{0}, lost{0}, missing{0};
    runtime::Percentiles round_trip{};
  };
  std::optional<Bank> bank;
  //! The glide scenario: the runway's height [m], and the touchdown (none: airborne at the end).
  std::optional<double> runway_m;
  std::optional<GroundContact> touchdown;
};

struct Summary {
  Mode mode{Mode::kLockstep};
  std::string scenario;
  ApproachProfile profile{ApproachProfile::kRunway};  //!< the approach scenario's
  bool lateral{false};  //!< the approaches flew the lateral axis too
  double dt_s{0.0};
  std::uint64_t samples{0};
  bool stopped_early{false};
  std::uint64_t missing_bank_commands{0};  //!< the lateral axis's intervals with no new bank command
  std::uint64_t tracker_writers_lost_liveliness{0}, tracker_deadline_misses{0};
  // Real time only.
  runtime::Percentiles publish_lateness{};
  std::uint64_t sim_overruns{0};
  runtime::Percentiles round_trip{};  //!< every aircraft's round trips together
  //! Real time: an answer's DDS source timestamp (the tracker's write) to its
  //! take here, the return leg of the round trip (CLOCK_REALTIME on both ends).
  runtime::Percentiles command_delivery{};
  std::uint64_t missing_commands{0}, lost_commands{0};  //!< over every aircraft
  std::vector<AircraftSummary> aircraft;

  nlohmann::json to_json() const;
  //! The person's view, on standard output.
  void print() const;
};

}  // namespace als::sim
