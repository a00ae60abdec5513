#pragma once
// als-sim's settings: the loop's parameter set plus the simulator's own.

#include <string>

#include "als/config/approach_config.hpp"
#include "als/config/config.hpp"
#include "als/loop/radar_faults.hpp"
#include "als/loop/closed_loop.hpp"
#include "als/runtime/node_settings.hpp"

namespace als::sim {

//! How the simulator paces the loop.
enum class Mode : std::uint8_t {
  kLockstep,  //!< sample n, wait for its command, integrate Δt: deterministic, no wall clock
  kRealtime,  //!< samples on absolute deadlines; commands act on arrival; never waits
};
const char* to_string(Mode m) noexcept;

//! The node's sections (runtime/node_settings.hpp): shard, the trackers'
//! shards (each aircraft's samples, reports and plans go to its shard's
//! partition; shard.index is unused here); http, /metrics (round trip and
//! lateness histograms).
struct SimConfig : runtime::NodeSettings {
  SimConfig() { security = runtime::SecuritySettings::of("simulator"); }
  LoopConfig loop{};
  ApproachConfig approach{};  //!< the approach scenario: geometry, dispersion (the tracker's [approach] too)
  struct Sim {
    std::string mode{"lockstep"};      //!< lockstep or realtime
    std::string scenario{"step"};      //!< as als-study simulate, plus glide and approach
    //! approach: aircraft k flies run first_run + k of the campaign drawn
    //! from scenario.seed (als-study montecarlo's run of that index)
    std::uint64_t first_run{0};
    std::uint64_t aircraft{1};         //!< simulated aircraft, ids first_aircraft_id + 0..N-1 (at most 4096)
    //! realtime: the radar's samples go out in this many evenly spaced slots
    //! of each period, aircraft k in slot k mod radar_slots, as a scanning
    //! radar's do (1: every aircraft at the period's start)
    std::uint64_t radar_slots{1};
    //! approach: the aircraft's report goes out before a radar sample when
    //! what the tracker acts on changed (coupled, flying commands, on the
    //! ground, a tilt) or this long after the last one; 0: before every sample [s]
    double report_period_s{0.0};
    std::uint64_t first_aircraft_id{1};  //!< the id of the first aircraft
    double answer_timeout_s{5.0};      //!< lockstep: longest wait for a command [s]
    double discovery_timeout_s{15.0};  //!< longest wait for the tracker to appear [s]
    std::uint64_t radar_readers{1};   //!< radar readers to wait for before the first sample (a tracker, a recorder, ...)
    double approach_speed_m_s{57.0};   //!< glide: ground speed that turns time to touchdown into range [m/s]
    double range_m{10000.0};           //!< other scenarios: a constant range [m]
    std::string turbulence{"scenario"};   //!< scenario, on or off
    std::string radar_noise{"scenario"};  //!< scenario, on or off
    double start_delay_s{0.2};            //!< realtime: first sample this long after start [s]
    bool plans{true};                     //!< publish the approach plans (false: the tracker sees aircraft it has no plan for)
    double fault_wait_s{0.0};             //!< lockstep: longest wait for a coasting command on a faulted slot [s]
    //! lockstep: mark the plans lockstep, so the tracker releases ticks by
    //! samples only (false: it keeps its deadlines, as for a radar that stalls)
    bool plan_lockstep{true};
    bool publish_truth{true};  //!< publish als_aircraft_truth beside every radar sample (for als-console)
  } sim{};
  //! Radar faults injected between measurement and wire (aircraft k: seed + k).
  RadarFaults::Params faults{};
  // Parsed from sim.* by finalize().
  Mode mode{Mode::kLockstep};
  Scenario scenario{Scenario::kStep};
  bool scenario_is_approach{false};  //!< sim.scenario = approach: scenario is unused
  DisturbanceOverride disturbances{};
  void finalize();
};

const ParameterTable<SimConfig>& sim_parameter_table();

}  // namespace als::sim
