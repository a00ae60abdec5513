#pragma once
// Real-time set-up of the calling thread, as ros2_control's and PX4's daemons
// do it: lock memory, SCHED_FIFO, pin to a CPU. Each step is optional and
// reports a warning (not a failure) when the system refuses it, so the same
// binary runs as a plain user, in a container and under systemd with
// CAP_SYS_NICE and CAP_IPC_LOCK.

#include <cstdint>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "als/config/parameter_table.hpp"
#include "als/runtime/clock.hpp"

namespace als::runtime {

struct RealtimeSettings {
  std::uint64_t fifo_priority{0};  //!< SCHED_FIFO priority 1..98 for the real-time thread; 0: leave the scheduler
  bool lock_memory{false};         //!< mlockall(MCL_CURRENT | MCL_FUTURE) and pre-fault the stack
  std::int64_t cpu{-1};            //!< pin the real-time thread to this CPU; −1: no pinning
  void validate() const;
};

template <class Root>
void add_realtime_entries(ParameterTable<Root>& t, std::function<RealtimeSettings&(Root&)> rt) {
  t.add("realtime", "fifo_priority", "-", "SCHED_FIFO priority of the real-time thread (1..98); 0: off",
        [rt](Root& r) { return &rt(r).fifo_priority; });
  t.add("realtime", "lock_memory", "-", "mlockall the process and pre-fault the stack",
        [rt](Root& r) { return &rt(r).lock_memory; });
  t.add("realtime", "cpu", "-", "pin the real-time thread to this CPU; -1: no pinning",
        [rt](Root& r) { return &rt(r).cpu; });
}

//! Applies the settings to the calling thread; returns one warning per step
//! the system refused (empty: all applied).
std::vector<std::string> apply_realtime(const RealtimeSettings& s);


}  // namespace als::runtime
