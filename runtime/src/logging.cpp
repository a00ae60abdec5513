#include "als/runtime/logging.hpp"

#include <csignal>
#include <cstdlib>
#include <memory>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>

namespace als::runtime {

bool setup_logging(const std::string& program) {
  // A closed pipe on stderr must not kill a daemon: writes fail instead.
  std::signal(SIGPIPE, SIG_IGN);
  const bool journal = std::getenv("JOURNAL_STREAM") != nullptr;
  std::shared_ptr<spdlog::logger> logger;
  if (journal) {
    logger = std::make_shared<spdlog::logger>(program, std::make_shared<spdlog::sinks::systemd_sink_mt>(program));
    logger->set_pattern("%v");
  } else {
    logger = std::make_shared<spdlog::logger>(program, std::make_shared<spdlog::sinks::stderr_sink_mt>());
    logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ " + program + ": %v");
  }
  logger->flush_on(spdlog::level::trace);  // every line reaches the log at once
  spdlog::set_default_logger(logger);
  return journal;
}

}  // namespace als::runtime
