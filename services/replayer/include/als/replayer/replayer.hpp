#pragma once
// als-replay's work: plays a recording's radar samples and plans into a tracker
// and compares the tracker's commands with the recorded ones.
//
//   als-replay approach.mcap                    # lockstep: each sample after the last one's answer
//   als-replay approach.mcap --speed 1          # at the recorded timing (--speed 4: four times faster)
//   als-replay approach.mcap --report-json r.json --require-identical
//   als-replay approach.mcap --set controller.kp=0.3   # into a tracker of its own, with these settings
//
// The tracker is whatever runs on the domain, or, with --tracker (or any
// --set or --tracker-config), an als-tracker this program starts for the
// replay and stops after it: the report shows what those settings would
// have commanded against the same radar feed. A fresh tracker (or one whose
// tracks of these aircraft have ended) gives the recorded tracker's start. In lockstep the plans are sent with their lockstep flag
// set, so the tracker releases ticks by samples only and the answer does not
// depend on how fast this machine is; each plan is sent, then awaited in the
// tracker's status, before the samples that follow it.
//
// Per aircraft: commands compared (matched by the tracker's command
// number), equal (bit for bit), missing, extra, max |difference|, the first
// divergence, and the costs of both series (record/approach.hpp).


#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "als/cli/security_options.hpp"

namespace als::replayer {

//! What als-replay is asked to do.
struct Options {
  std::string recording;
  std::uint64_t domain{0};
  double speed{0.0};  // 0: lockstep
  std::vector<std::uint32_t> aircraft;
  double dt_s{0.05};
  double answer_timeout_s{0.5};
  double discovery_timeout_s{30.0};
  double plan_timeout_s{10.0};
  std::string report_json, commands_csv;
  bool require_identical{false};
  cli::SecurityOptions security;
  bool own_tracker{false};
  std::optional<std::string> tracker_config;
  std::vector<std::string> tracker_sets;
  std::string tracker_exe;
};

//! Plays the recording, compares, reports; 3 when require_identical and the
//! commands differ. stop (a signal) ends the play early.
int run_replay(const Options& o, const std::atomic<bool>& stop);

}  // namespace als::replayer
