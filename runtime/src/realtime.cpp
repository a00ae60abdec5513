#include "als/runtime/realtime.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <spdlog/spdlog.h>

#include "als/blocks/parameter_error.hpp"

namespace als::runtime {

void RealtimeSettings::validate() const {
  require_closed("fifo_priority", static_cast<double>(fifo_priority), 0.0, 98.0);
  require_closed("cpu", static_cast<double>(cpu), -1.0, 1023.0);
  require_closed("spin_s", spin_s, 0.0, 0.01);
  require_closed("cpu_latency_us", static_cast<double>(cpu_latency_us), -1.0, 1e6);
}

namespace {
// The kernel's PM QoS interface for the CPUs' wake-up latency: a request is
// one s32 [µs] written to an open file, and lasts until the file is closed.
constexpr const char* kCpuLatencyDevice = "/dev/cpu_dma_latency";
}  // namespace

CpuLatencyRequest::CpuLatencyRequest(std::int64_t latency_us) : asked_us_(latency_us < 0 ? -1 : latency_us) {
  if (latency_us < 0) return;
  const int fd = ::open(kCpuLatencyDevice, O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    warning_ = std::string("realtime.cpu_latency_us: cannot open ") + kCpuLatencyDevice + " (" +
               std::strerror(errno) + "): the CPUs keep the machine's idle states; it needs write access "
               "to the device (root, or a udev rule)";
    return;
  }
  const auto value = static_cast<std::int32_t>(latency_us);
  if (::write(fd, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
    warning_ = std::string("realtime.cpu_latency_us: writing ") + kCpuLatencyDevice + " failed (" +
               std::strerror(errno) + ")";
    ::close(fd);
    return;
  }
  fd_ = fd;
}

CpuLatencyRequest::~CpuLatencyRequest() {
  if (fd_ >= 0) ::close(fd_);
}

void log_cpu_latency(const CpuLatencyRequest& request) {
  if (!request.warning().empty())
    spdlog::warn("{}", request.warning());
  else if (request.held())
    spdlog::info("CPU wake-up latency {} us asked of the kernel (PM QoS; the limit now {} us){}", request.asked_us(),
                 CpuLatencyRequest::current_us(),
                 request.asked_us() == 0 ? ": idle CPUs poll instead of halting, every idle CPU of the machine spins" : "");
}

std::int64_t CpuLatencyRequest::current_us() noexcept {
  const int fd = ::open(kCpuLatencyDevice, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  std::int32_t value = 0;
  const bool ok = ::read(fd, &value, sizeof value) == static_cast<ssize_t>(sizeof value);
  ::close(fd);
  return ok ? value : -1;
}

namespace {
// Touches a stack region so its pages are resident before the loop runs.
void prefault_stack() {
  volatile unsigned char stack[256 * 1024];
  for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
}
}  // namespace

std::vector<std::string> apply_realtime(const RealtimeSettings& s) {
  std::vector<std::string> warnings;
  if (s.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      warnings.push_back(std::string("mlockall failed (") + std::strerror(errno) +
                         "): memory may page; grant CAP_IPC_LOCK or raise LimitMEMLOCK");
    else
      prefault_stack();
  }
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(s.cpu), &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0)
      warnings.push_back("CPU affinity to CPU " + std::to_string(s.cpu) + " failed (" + std::strerror(errno) + ")");
  }
  if (s.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = static_cast<int>(s.fifo_priority);
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0)
      warnings.push_back("SCHED_FIFO priority " + std::to_string(s.fifo_priority) + " refused (" +
                         std::strerror(errno) + "): running with the default scheduler; grant CAP_SYS_NICE "
                         "or LimitRTPRIO");
  }
  return warnings;
}

std::vector<std::string> apply_realtime_process(const RealtimeSettings& s) {
  auto process = s;
  process.cpu = -1;
  return apply_realtime(process);
}

std::vector<std::string> apply_realtime_pin(const RealtimeSettings& s) {
  if (s.cpu < 0) return {};
  RealtimeSettings pin;
  pin.cpu = s.cpu;
  return apply_realtime(pin);
}

void leave_realtime() noexcept {
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
}

}  // namespace als::runtime
