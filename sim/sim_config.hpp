#pragma once
// als-sim's settings: the loop's parameter set plus the simulator's own.

#include <string>

#include "als/config/config.hpp"
#include "als/loop/radar_faults.hpp"
#include "realtime.hpp"
#include "runtime.hpp"

namespace als::sim {

struct SimConfig {
  LoopConfig loop{};
  runtime::DdsSettings dds{};
  runtime::RealtimeSettings realtime{};
  struct Sim {
    std::string mode{"lockstep"};      //!< lockstep or realtime
    std::string scenario{"step"};      //!< as als-study simulate, plus glide
    std::uint64_t aircraft{1};         //!< simulated aircraft, ids 1..N
    double answer_timeout_s{5.0};      //!< lockstep: longest wait for a command [s]
    double discovery_timeout_s{15.0};  //!< longest wait for the tracker to appear [s]
    double approach_speed_m_s{57.0};   //!< glide: ground speed that turns time to touchdown into range [m/s]
    double range_m{10000.0};           //!< other scenarios: a constant range [m]
    std::string turbulence{"scenario"};   //!< scenario, on or off
    std::string radar_noise{"scenario"};  //!< scenario, on or off
    double start_delay_s{0.2};            //!< realtime: first sample this long after start [s]
    bool plans{true};                     //!< publish the approach plans (false: the tracker sees aircraft it has no plan for)
    double fault_wait_s{0.0};             //!< lockstep: longest wait for a coasting command on a faulted slot [s]
  } sim{};
  //! Radar faults injected between measurement and wire (aircraft k: seed + k).
  RadarFaults::Params faults{};
  void finalize();
};

const ParameterTable<SimConfig>& sim_parameter_table();

}  // namespace als::sim
