#pragma once
// One aircraft's account of the commands that came back: on time, late,
// stale, coasting or lost; round trips; which tracker writer sent them
// (restarts and failovers); the longest gap between new commands; and
// whether a command ever answered a sample the tracker must not use.
//
// A command's seq orders it within one tracker's writer: a new writer (a
// restarted tracker, or the standby taking ownership) starts a new order.
//
// One ledger per axis: C is als_wire_PitchCommand or als_wire_BankCommand
// (the same header fields: seq, answers_seq, answers_measured_at_ns, state).

#include <array>
#include <cstdint>
#include <vector>

#include "als.h"
#include "als/sim/config.hpp"

namespace als::sim {

template <class C>
class CommandLedgerT {
 public:
  //! Starts the interval of sample n; faulted: its sample will not be answered as sent.
  void begin_interval(std::uint64_t n, bool faulted) noexcept;

  //! What a command arriving at now_ns means for the aircraft.
  struct Verdict {
    bool newer{false};     //!< newer than the command being flown: it replaces it
    bool answers{false};   //!< lockstep: the command to fly for this interval
  };
  //! Classifies and counts one command; must_not_use: whether the sample it
  //! answers was one the tracker must refuse.
  Verdict on_command(const C& c, dds_instance_handle_t writer, Mode mode, std::int64_t now_ns,
                     bool answers_must_not_use);
  //! The command flown takes seq (lockstep: the answer of the interval).
  void fly(std::uint64_t seq) noexcept { cmd_seq_ = seq; }
  //! Ends the interval: counts it missing when no new command came.
  void end_interval() noexcept;

  bool answered() const noexcept { return answered_; }
  const C& answer() const noexcept { return answer_; }
  std::int64_t answer_rtt_ns() const noexcept { return answer_rtt_ns_; }
  bool faulted() const noexcept { return faulted_; }

  // The account.
  std::uint64_t on_time{0}, late{0}, coasting{0}, lost{0}, stale{0}, missing{0}, bad_samples_used{0};
  std::uint64_t writers_seen{0};
  std::int64_t max_command_gap_ns{0};
  std::array<std::uint64_t, 4> by_state{};
  bool left_tracking{false};  //!< a command said anything but tracking after acquisition
  std::vector<std::int64_t> rtt_ns{};

 private:
  std::uint64_t n_{0};
  bool faulted_{false};      //!< this interval's sample will not be answered as sent
  bool answered_{false};
  bool got_command_{false};  //!< a new command arrived in this interval
  C answer_{};
  std::int64_t answer_rtt_ns_{0};
  std::uint64_t cmd_seq_{0};            //!< tracker's seq of the command flown (newest wins)
  dds_instance_handle_t writer_{0};     //!< the tracker writer of the last command
  std::int64_t last_command_ns_{0};
};

using CommandLedger = CommandLedgerT<als_wire_PitchCommand>;
using BankLedger = CommandLedgerT<als_wire_BankCommand>;

}  // namespace als::sim
