// The real-time runner: radar samples on absolute deadlines, commands acting
// at their arrival instant, the sim never waiting for the tracker.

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
  // The last 0.2 ms before a deadline: sleep, do not poll.
  const std::int64_t guard = to_ns(0.0002);
  std::int64_t next_progress = t0 + to_ns(1.0);
  for (std::uint64_t n = 0; n < samples && !stop_; ++n) {
    const std::int64_t deadline = t0 + static_cast<std::int64_t>(n) * period;
    // Until sample n is due: commands for sample n − 1 act as they arrive;
    // half-way, the truth of sample n − 1 goes out.
    bool truth_due = n > 0;
    const std::int64_t truth_at = deadline - period / 2;
    for (;;) {
      take_commands();
      std::int64_t now = runtime::monotonic_ns();
      if (truth_due && now >= truth_at) {
        publish_truth();
        truth_due = false;
        now = runtime::monotonic_ns();
      }
      std::int64_t next_due = truth_due ? truth_at : INT64_MAX;
      for (auto& a : aircraft_) next_due = std::min(next_due, send_due(a, n, now));
      if (now >= deadline - guard || stop_) break;
      session_.wait(std::min(deadline - guard, next_due) - now);
    }
    runtime::sleep_until_ns(deadline);
    if (n > 0) {
      finish_samples();
      samples_run_ = n;
    }
    if (stop_ || all_finished()) break;
    const std::int64_t lateness = runtime::monotonic_ns() - deadline;
    publish_lateness_ns_.push_back(lateness);
    metrics_.lateness.observe_ns(lateness);
    if (lateness > period) ++sim_overruns_;
    session_.poll_tracker_liveliness();
    publish_samples(n);
    if (process_faults_.pause_after && *process_faults_.pause_after == n)
      std::this_thread::sleep_for(std::chrono::duration<double>(process_faults_.pause_s));
    if (runtime::monotonic_ns() > next_progress) {
      progress(n);
      next_progress += to_ns(1.0);
    }
  }
  if (!stop_ && !all_finished()) {
    // The last interval: fly it out, taking its answers as they come.
    const std::int64_t end = t0 + static_cast<std::int64_t>(samples) * period;
    for (;;) {
      take_commands();
      const std::int64_t now = runtime::monotonic_ns();
      if (now >= end) break;
      session_.wait(end - now);
    }
    publish_truth();
    finish_samples();
    samples_run_ = samples;
  }
}

}  // namespace als::sim
