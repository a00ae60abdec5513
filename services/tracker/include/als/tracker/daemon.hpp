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

//! From now on a SIGINT or SIGTERM is kept until run_daemon's loop is up and
//! then acted on as a stop (exit 0), instead of ending the process (exit
//! 143) while it loads its configuration or opens its secured participant.
//! Call first in main; run_daemon calls it too.
void hold_stop_signals();

//! Runs until SIGINT or SIGTERM; returns the process exit code.
int run_daemon(const TrackerConfig& config, const DaemonOptions& options);

}  // namespace als::tracker
