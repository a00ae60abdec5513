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
  //! Predictive spin [s]: where the next message is due, poll for it
  //! (yielding the CPU to the receive thread) instead of sleeping, so the
  //! CPU is awake and warm when it arrives: the tracker from spin_s before
  //! the radar's next sample is due until spin_s after (up to 2·spin_s/Δt
  //! of a CPU), the sim for up to spin_s after each send, for its answers.
  //! 0: off.
  double spin_s{0.0};
  //! The CPU wake-up latency the process asks of the kernel (PM QoS,
  //! /dev/cpu_dma_latency) for as long as it runs [µs]. 0: the idle
  //! governor never halts a CPU but polls, so a wake-up costs no exit from
  //! a halted CPU (on a VM: no exit to the hypervisor and back); every idle
  //! CPU of the machine then spins, a full core each. −1: leave the machine's.
  std::int64_t cpu_latency_us{-1};
  void validate() const;
};

//! The PM QoS request of RealtimeSettings::cpu_latency_us: held while this
//! lives (the kernel drops it with the file, also when the process dies).
class CpuLatencyRequest {
 public:
  //! latency_us < 0: no request.
  explicit CpuLatencyRequest(std::int64_t latency_us);
  ~CpuLatencyRequest();
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;
  bool held() const noexcept { return fd_ >= 0; }
  //! The latency asked for [µs]; −1: none.
  std::int64_t asked_us() const noexcept { return asked_us_; }
  //! Why a request was refused (empty: held, or none asked).
  const std::string& warning() const noexcept { return warning_; }
  //! The machine's CPU latency limit now, all requests together [µs]; −1
  //! when it cannot be read.
  static std::int64_t current_us() noexcept;

 private:
  std::int64_t asked_us_{-1};
  int fd_{-1};
  std::string warning_;
};

template <class Root>
void add_realtime_entries(ParameterTable<Root>& t, std::function<RealtimeSettings&(Root&)> rt) {
  t.add("realtime", "fifo_priority", "-", "SCHED_FIFO priority of the real-time thread (1..98); 0: off",
        [rt](Root& r) { return &rt(r).fifo_priority; });
  t.add("realtime", "lock_memory", "-", "mlockall the process and pre-fault the stack",
        [rt](Root& r) { return &rt(r).lock_memory; });
  t.add("realtime", "cpu", "-", "pin the real-time thread to this CPU; -1: no pinning",
        [rt](Root& r) { return &rt(r).cpu; });
  t.add("realtime", "spin_s", "s",
        "predictive spin: the tracker polls for the next sample from this long before it is due until this long "
        "after (CPU: up to 2 spin_s / dt), the sim for up to this long after each send for its answers; 0: sleep",
        [rt](Root& r) { return &rt(r).spin_s; });
  t.add("realtime", "cpu_latency_us", "us",
        "the CPU wake-up latency asked of the kernel while running (PM QoS); 0: idle CPUs poll instead of halting "
        "(each idle CPU of the machine spins); -1: leave the machine's",
        [rt](Root& r) { return &rt(r).cpu_latency_us; });
}

//! Logs what became of a request: held (and what it costs), or the warning.
void log_cpu_latency(const CpuLatencyRequest& request);

//! Applies the settings to the calling thread; returns one warning per step
//! the system refused (empty: all applied).
std::vector<std::string> apply_realtime(const RealtimeSettings& s);

//! Applies the settings to the whole process before its DDS participant
//! exists, so that Cyclone's receive threads (on the data path) inherit
//! SCHED_FIFO and the memory lock; the CPU pin is left for the real-time
//! thread (apply_realtime_pin). A thread that must not run real time (an
//! Asio thread) calls leave_realtime() first.
std::vector<std::string> apply_realtime_process(const RealtimeSettings& s);
//! The CPU pin of s for the calling thread (none when s.cpu < 0).
std::vector<std::string> apply_realtime_pin(const RealtimeSettings& s);
//! The calling thread back to SCHED_OTHER.
void leave_realtime() noexcept;


}  // namespace als::runtime
