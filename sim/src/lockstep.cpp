// The lockstep runner: publish sample n, wait for the command that answers
// it, integrate one Δt. Waits have timeouts only to report a silent tracker;
// nothing in the result depends on how long a wait took.

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>

#include "als/runtime/clock.hpp"
#include "als/sim/simulator.hpp"

namespace als::sim {
namespace {

// How long an unanswered sample waits before it goes again [s]: longer than
// a loaded tracker's answer, far shorter than sim.answer_timeout_s.
constexpr double kResendAfter_s = 1.0;

}  // namespace

void Simulator::run_lockstep(std::uint64_t samples) {
  std::int64_t next_progress = started_ns_ + to_ns(2.0);
  for (std::uint64_t n = 0; n < samples && !stop_; ++n) {
    session_.poll_tracker_liveliness();
    publish_samples(n);
    // Lockstep only: in real time the wait would delay the slots after it.
    if (n == 0) session_.confirm_radar_readers();
    const std::int64_t start = runtime::monotonic_ns();
    const std::int64_t give_up = start + to_ns(c_.sim.answer_timeout_s);
    // A faulted slot gets no answer, and by default the sim does not wait
    // for one: the last command stays in force, and the tracker coasts the
    // slot when the next sample shows it was skipped (the filters' time is
    // the radar's seq). sim.fault_wait_s waits that long for what the
    // tracker makes of the slot.
    const std::int64_t faulted_give_up = start + to_ns(c_.sim.fault_wait_s);
    // A command written before the tracker's writer matched our reader is
    // lost (the topic is volatile): until one has come, an unanswered sample
    // goes again every kResendAfter_s, and the tracker answers the copy with
    // the command it made for it (a duplicate of its last used sample).
    std::int64_t resend_at = start + to_ns(kResendAfter_s);
    for (;;) {
      take_commands();
      take_bank_commands();
      const std::int64_t now = runtime::monotonic_ns();
      if (now >= resend_at) {
        resend_at = now + to_ns(kResendAfter_s);
        for (auto& a : aircraft_)
          if (!a.finished && !a.commands.answered() && !a.commands.faulted() && a.commands.writers_seen == 0 &&
              a.last_sent && a.last_sent->first.seq == n) {
            if (a.resent++ == 0)
              spdlog::warn("aircraft {}: no command for radar sample {} within {} s: sending it again (the "
                           "tracker's command writer may not have matched this reader yet)", a.id, n, kResendAfter_s);
            // The same sample, stamped now: a copy is a new transmission, not an old measurement.
            auto copy = a.last_sent->first;
            copy.measured_at_ns = runtime::monotonic_ns();
            send(a, copy, dds_time());
          }
        // The same for the lateral axis, whose commands come from a writer of their own.
        for (auto& a : aircraft_)
          if (a.lateral && !a.finished && !a.banks.answered() && a.banks.writers_seen == 0 && a.last_lateral_sent &&
              a.last_lateral_sent->first.seq == n) {
            if (a.lateral_resent++ == 0)
              spdlog::warn("aircraft {}: no bank command for lateral sample {} within {} s: sending it again", a.id, n,
                           kResendAfter_s);
            auto copy = a.last_lateral_sent->first;
            copy.measured_at_ns = runtime::monotonic_ns();
            session_.send_lateral(copy, dds_time());
          }
        session_.flush_radar();
      }
      const auto open = std::find_if(aircraft_.begin(), aircraft_.end(), [&](const Aircraft& a) {
        return !a.finished && ((!a.commands.answered() && (!a.commands.faulted() || now < faulted_give_up)) ||
                               (a.lateral && !a.banks.answered()));
      });
      if (open == aircraft_.end() || stop_) break;
      if (now > give_up)
        throw std::runtime_error(std::string(open->commands.answered() ? "no bank command" : "no command") +
                                 " for aircraft " + std::to_string(open->id) + ", radar sample " +
                                 std::to_string(n) + " (t = " + std::to_string(static_cast<double>(n) * dt_s_) +
                                 " s) within " + std::to_string(c_.sim.answer_timeout_s) + " s");
      session_.wait(std::min<std::int64_t>({give_up - now, to_ns(0.05),
                                            std::max<std::int64_t>(faulted_give_up - now, to_ns(0.001)),
                                            std::max<std::int64_t>(resend_at - now, to_ns(0.001))}));
    }
    // The answer is δc(n) for the whole interval (model.md, step 6); a
    // refused sample leaves the last command in force.
    for (auto& a : aircraft_) {
      if (a.finished) continue;
      if (a.commands.answered()) {
        a.cmd_rad = fly_command(a, a.commands.answer(), n);
        a.commands.fly(a.commands.answer().seq);
      }
      // The bank after the pitch command: its coupling decides whether it is flown.
      if (a.lateral && a.banks.answered()) {
        a.bank_cmd_rad = a.banks.answer().bank_cmd_rad;
        a.banks.fly(a.banks.answer().seq);
        a.bank_rad = flown_bank(a);
      }
    }
    publish_truth();
    finish_samples();
    samples_run_ = n + 1;
    if (all_finished()) break;
    if (process_faults_.pause_after && *process_faults_.pause_after == n)
      std::this_thread::sleep_for(std::chrono::duration<double>(process_faults_.pause_s));
    if (runtime::monotonic_ns() > next_progress) {
      progress(n);
      next_progress += to_ns(2.0);
    }
  }
}

}  // namespace als::sim
