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

//! The signals while the daemon starts (it loads its configuration and opens
//! its secured participant, seconds on a loaded machine), until run_daemon's
//! loop handles them: a SIGINT or SIGTERM is kept and then acted on as a stop
//! (exit 0, not the default action's 143); a SIGHUP (a reload) is ignored, not
//! fatal. Call first in main; run_daemon calls it too.
void hold_signals_while_starting();

//! Runs until SIGINT or SIGTERM; returns the process exit code.
int run_daemon(const TrackerConfig& config, const DaemonOptions& options);

}  // namespace als::tracker
