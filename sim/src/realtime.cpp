// The real-time runner: radar samples on absolute deadlines, commands acting
// at their arrival instant, the sim never waiting for the tracker. With
// sim.radar_slots > 1 the period is cut into evenly spaced send slots, and
// aircraft k's samples go out in slot k mod radar_slots, as a scanning
// radar's do: the tracker sees a steady stream, not one burst per period.

#include <algorithm>
#include <chrono>
#include <thread>

#include "als/runtime/clock.hpp"
#include "als/runtime/realtime.hpp"
#include "als/sim/simulator.hpp"

namespace als::sim {

void Simulator::run_realtime(std::uint64_t samples) {
  const std::int64_t period = to_ns(dt_s_);
  const std::int64_t t0 = runtime::monotonic_ns() + to_ns(c_.sim.start_delay_s);
  const auto slots = static_cast<std::int64_t>(slots_);
  // Slot g of sample n leaves at t0 + n·Δt + g·Δt/slots.
  const auto due = [&](std::uint64_t n, std::uint64_t g) {
    return t0 + static_cast<std::int64_t>(n) * period + static_cast<std::int64_t>(g) * period / slots;
  };
  // The last 0.2 ms before a deadline: sleep, do not poll.
  const std::int64_t guard = std::min<std::int64_t>(to_ns(0.0002), period / slots / 2);
  // Takes commands (they act as they arrive) until deadline − guard; half a
  // period after sample n − 1 left, its truth goes out.
  std::int64_t truth_at = INT64_MAX;
  std::uint64_t current = 0;  // the sample about to go out
  // realtime.spin_s: after a send, poll for its answers (until they are all
  // in, or until spin_until) instead of sleeping.
  const std::int64_t spin = to_ns(c_.realtime.spin_s);
  std::int64_t spin_until = 0;
  std::uint64_t spin_slot = 0;
  const auto slot_answered = [&](std::uint64_t g) {
    for (std::size_t k = g; k < aircraft_.size(); k += slots_)
      if (!aircraft_[k].finished && !aircraft_[k].commands.answered()) return false;
    return true;
  };
  const auto wait_until = [&](std::int64_t deadline) {
    for (;;) {
      take_commands();
      take_bank_commands();
      std::int64_t now = runtime::monotonic_ns();
      if (now >= truth_at) {
        publish_truth();
        truth_at = INT64_MAX;
        now = runtime::monotonic_ns();
      }
      std::int64_t next_due = truth_at;
      if (may_hold_) {
        for (auto& a : aircraft_) next_due = std::min(next_due, send_due(a, current, now));
        session_.flush_radar();
      }
      if (now >= deadline - guard || stop_) break;
      if (now < spin_until && !slot_answered(spin_slot)) {
        std::this_thread::yield();
        continue;
      }
      session_.wait(std::min(deadline - guard, next_due) - now);
    }
  };
  std::int64_t next_progress = t0 + to_ns(1.0);
  bool done = false;
  for (std::uint64_t n = 0; n < samples && !done; ++n) {
    current = n;
    if (n > 0) truth_at = due(n, 0) - period / 2;
    for (std::uint64_t g = 0; g < slots_; ++g) {
      const std::int64_t deadline = due(n, g);
      wait_until(deadline);
      runtime::sleep_until_ns(deadline);
      if (n > 0) {
        finish_samples(g);
        if (g + 1 == slots_) samples_run_ = n;
      }
      if (stop_ || all_finished()) {
        done = true;
        break;
      }
      const std::int64_t lateness = runtime::monotonic_ns() - deadline;
      publish_lateness_ns_.push_back(lateness);
      metrics_.lateness.observe_ns(lateness);
      if (lateness > period) ++sim_overruns_;
      if (g == 0) session_.poll_tracker_liveliness();
      publish_samples(n, g);
      if (spin > 0) {
        spin_until = runtime::monotonic_ns() + spin;
        spin_slot = g;
      }
    }
    if (done) break;
    if (process_faults_.pause_after && *process_faults_.pause_after == n)
      std::this_thread::sleep_for(std::chrono::duration<double>(process_faults_.pause_s));
    if (runtime::monotonic_ns() > next_progress) {
      progress(n);
      next_progress += to_ns(1.0);
    }
  }
  if (!stop_ && !all_finished()) {
    // The last interval: fly it out, taking its answers as they come.
    truth_at = INT64_MAX;
    for (std::uint64_t g = 0; g < slots_; ++g) {
      const std::int64_t end = due(samples, g);
      wait_until(end + guard);
      finish_samples(g);
      // What the tracker sends after the radar's last sample (its coasting
      // ticks) is not part of the flight.
      for (std::size_t k = g; k < aircraft_.size(); k += slots_) aircraft_[k].closed = true;
    }
    publish_truth();
    samples_run_ = samples;
  }
}

}  // namespace als::sim
