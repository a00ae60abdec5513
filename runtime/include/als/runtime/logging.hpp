#pragma once
// The programs' log: under systemd (JOURNAL_STREAM names the journal's
// stream on stderr) straight to journald with its priorities, so
// `journalctl -p warning` shows the warnings; otherwise stderr with a
// timestamp, the level and the program's name. SIGPIPE is ignored, so a
// daemon whose stderr reader went away keeps running.

#include <string>

namespace als::runtime {

//! Installs the default spdlog logger for program; returns true when it
//! logs to journald.
bool setup_logging(const std::string& program);

}  // namespace als::runtime
