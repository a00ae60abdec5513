#pragma once
// als-tracker as a daemon: the DDS participant and the real-time loop on the
// calling thread; on an Asio thread the signals (SIGINT/SIGTERM stop within
// one period, SIGHUP reloads), the event log (drained every period), the
// status topic, the systemd watchdog; at exit the summary and the timing
// JSON.

#include <optional>
#include <string>
#include <vector>

#include "als/tracker/config.hpp"

namespace als::tracker {

struct DaemonOptions {
  std::optional<std::string> config_path;  //!< reread on SIGHUP
  std::vector<std::string> overrides;      //!< --set, applied again on SIGHUP
};

//! Runs until SIGINT or SIGTERM; returns the process exit code.
int run_daemon(const TrackerConfig& config, const DaemonOptions& options);

}  // namespace als::tracker
