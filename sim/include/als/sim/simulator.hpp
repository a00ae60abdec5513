#pragma once
// The plant simulator: one or more aircraft (libals' SimulatedAircraft: the
// AircraftModel, turbulence and radar noise) whose radar samples go to the
// tracker and whose pitch commands come back over the Session.
//
//   lockstep (lockstep.cpp): publish sample n, wait for the command that
//   answers it, integrate one Δt, repeat. Deterministic and faster than real
//   time; with the same scenario, seed and config it equals `als-study
//   simulate`, however slow the machine (the plans tell the tracker to
//   release ticks by samples only).
//
//   With the lateral axis (approach.lateral, the approach scenario) each
//   radar sample n goes with lateral sample n, and bank command n comes back
//   beside pitch command n: lockstep waits for both, and the bank is flown
//   while the aircraft is coupled (wings level before), as ApproachFlight
//   flies it offline.
//
//   real time (realtime.cpp): the radar publishes at 1/Δt on absolute
//   deadlines (in sim.radar_slots evenly spaced slots of the period); a
//   command takes effect when it arrives (the RK4 interval is split at the
//   arrival instant); the sim never waits for the tracker.

#include <atomic>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "als/approach/approach_aircraft.hpp"
#include "als/io/csv_writer.hpp"
#include "als/loop/closed_loop.hpp"
#include "als/runtime/metrics.hpp"
#include "als/sim/command_ledger.hpp"
#include "als/sim/config.hpp"
#include "als/sim/fault_schedule.hpp"
#include "als/sim/session.hpp"
#include "als/sim/summary.hpp"

namespace als::sim {

//! Aircraft k (0-based) flies its own variant of the scenario: its own seed
//! (seed + k) and a reference scaled by (k mod 256) + 1, so each of 256 has
//! its own target.
ScenarioParams for_aircraft(ScenarioParams s, std::uint64_t k);

class Simulator {
 public:
  //! stop: set from a signal handler; the runs return at the next sample.
  Simulator(const SimConfig& c, const ProcessFaults& faults, const std::atomic<bool>& stop);

  //! Discovery, then (sim.plans) the plans, acknowledged.
  void connect();
  //! Runs samples samples in the configured mode, rows to csv when given.
  void run(std::uint64_t samples, io::CsvWriter* csv);
  //! Retires every radar instance, as a radar does when a track ends.
  void retire();
  Summary summary() const;

  //! Live figures for /metrics, read from another thread (wait-free updates).
  struct Metrics {
    runtime::BucketHistogram round_trip{runtime::latency_histogram()};  //!< sample sent to its command back
    runtime::BucketHistogram lateness{runtime::latency_histogram()};    //!< real time: publish after its deadline
    std::atomic<std::uint64_t> samples_sent{0};      //!< radar samples written
    std::atomic<std::uint64_t> commands_taken{0};    //!< pitch commands taken from DDS (ours)
    std::atomic<std::uint64_t> late_commands{0};     //!< answered a sample after the next one left
    std::atomic<std::uint64_t> aircraft{0};
  };
  const Metrics& metrics() const noexcept { return metrics_; }

 private:
  struct Aircraft {
    Aircraft(std::uint32_t id_, SimulatedAircraft world_, ScenarioParams settings_, FaultSchedule faults_)
        : id(id_), world(std::move(world_)), settings(settings_), faults(std::move(faults_)) {}
    std::uint32_t id;
    SimulatedAircraft world;
    ScenarioParams settings;
    FaultSchedule faults;
    CommandLedger commands{};
    BankLedger banks{};                  //!< the lateral axis's commands
    bool lateral{false};                 //!< it flies the lateral axis
    SimulatedAircraft::Measurement m{};  //!< the sample in flight
    std::int64_t published_ns{0};        //!< when sample m.n left, sim clock
    double cmd_rad{0.0};                 //!< the command being flown
    double bank_cmd_rad{0.0};            //!< the last bank command received [rad]
    double bank_rad{0.0};                //!< the bank command being flown [rad] (wings level while uncoupled)
    double y0_m{0.0}, psi0_rad{0.0};     //!< lateral position and heading at the sample in flight
    double reference_m{0.0};             //!< r of the last row: the reference in force (the tracker's when answered)
    double flown_s{0.0};                 //!< time of the current interval already integrated [s]
    std::vector<double> altitude{}, tracking_error{};
    std::uint64_t messages_sent{0};      //!< radar samples written, duplicates included
    //! The last sample written and its stamp: sent again, in lockstep, while
    //! no command has come from any tracker writer (the start's race).
    std::optional<std::pair<als_wire_RadarSample, dds_time_t>> last_sent{};
    std::uint64_t resent{0};
    std::optional<std::pair<als_wire_LateralSample, dds_time_t>> last_lateral_sent{};
    std::uint64_t lateral_resent{0};
    std::uint64_t nonfinite_messages{0}, outlier_messages{0}, finite_duplicates{0};
    // The approach scenario.
    std::optional<ApproachAircraft> approach{};
    ApproachRun run{};
    double z0_m{0.0}, climb0_m_s{0.0};   //!< the aircraft at the sample in flight
    struct Reported {
      bool any{false}, coupled{false}, flying{false}, on_ground{false};
      std::uint64_t tilts{0};
      double at_s{0.0};
    } reported{};                        //!< the last report sent
    // The glide scenario: the runway's height, and the aircraft on it.
    std::optional<double> runway_m{};
    std::optional<GroundContact> touchdown{};
    bool finished{false};                //!< touched down or waved off: retired, no more samples
    bool closed{false};                  //!< its last interval is over: a later command is not the flight's
  };

  //! The glide scenario: an aircraft at or below the runway's height has
  //! touched down (reported once) and rests on the runway from then on.
  void touch_ground(Aircraft& a);
  void run_lockstep(std::uint64_t samples);
  void run_realtime(std::uint64_t samples);
  //! Sample n of every aircraft in the send slot: measure (step 1), inject
  //! the radar's faults, publish, start the interval.
  void publish_samples(std::uint64_t n, std::uint64_t slot = 0);
  void send(Aircraft& a, const als_wire_RadarSample& s, dds_time_t stamp);
  //! The true state at the sample in flight, for a console: off the round
  //! trip's path (real time: half a period after the sample; lockstep: after
  //! its command), so a watching console never delays a command.
  void publish_truth();
  //! Held-back samples due now; the next due time [ns] (INT64_MAX: none).
  std::int64_t send_due(Aircraft& a, std::uint64_t slot, std::int64_t now_ns);
  //! Takes every pending command; in real time the newest acts at its
  //! arrival instant, in lockstep the answer is kept for the interval.
  void take_commands();
  void take_bank_commands();
  //! What the aircraft flies of its last bank command: it while coupled,
  //! within the coupler's bank limit of the phase, wings level before (and
  //! after a tilt), as ApproachFlight.
  static double flown_bank(const Aircraft& a) noexcept;
  //! Real time: flies the commands in force up to the arrival at now_ns.
  void fly_to_arrival(Aircraft& a, std::int64_t now_ns) noexcept;
  //! Closes the sample in flight of every aircraft in the send slot: the
  //! rest of the interval (step 6), the record.
  void finish_samples(std::uint64_t slot = 0);
  void progress(std::uint64_t n) const;
  //! The approach scenario: the command c of sample n reaches the aircraft; returns what it flies [rad].
  double fly_command(Aircraft& a, const als_wire_PitchCommand& c, std::uint64_t n);
  //! The aircraft's report, before its radar sample n (and at once on touchdown).
  void report(Aircraft& a, std::uint64_t n);
  //! Before sample n at t_s: a report is due (sim.report_period_s).
  bool report_due(const Aircraft& a, double t_s) const noexcept;
  bool all_finished() const noexcept;
  //! The range the radar reports for a (RadarSample.range_m): the approach's, the glide
  //! scenario's to touchdown, or sim.range_m.
  double range_m(const Aircraft& a) const;

  SimConfig c_;
  double dt_s_;
  ApproachGuidanceParams guidance_{};  //!< the approach scenario's (the wave-off window)
  bool lockstep_plans_;  //!< the plans tell the tracker to release ticks by samples only
  std::uint64_t slots_;  //!< send slots per period (sim.radar_slots in real time, else 1)
  std::size_t finished_{0};  //!< aircraft whose approach ended
  bool may_hold_;        //!< the faults delay or reorder samples (held back, released by time)
  ProcessFaults process_faults_;
  std::uint64_t commands_dropped_{0};  //!< of process_faults_.drop_first_commands
  const std::atomic<bool>& stop_;
  Session session_;
  std::vector<Aircraft> aircraft_;
  io::CsvWriter* csv_{nullptr};
  std::uint64_t samples_run_{0}, samples_planned_{0}, sim_overruns_{0};
  std::int64_t started_ns_{0};
  std::vector<std::int64_t> publish_lateness_ns_;
  std::vector<std::int64_t> command_delivery_ns_;  //!< answers only, every aircraft
  Metrics metrics_;
};

}  // namespace als::sim
