#pragma once
// The tracker's HTTP endpoints for operators and their monitoring, served on
// the daemon's Asio thread (never the real-time thread; everything read here
// is the core's relaxed atomics and wait-free histograms):
//   /metrics  Prometheus text: samples by fate (total and per aircraft),
//             ticks, overruns, deadline misses, commands by track state,
//             tracks by state, write failures, tick compute time and sample
//             age histograms, the HTTP server's own refusals
//   /healthz  200 while the real-time loop's heartbeat moves (it advances at
//             least every 0.1 s; unmoved for kStallS: 503)
//   /readyz   200 when the participant is up, the loop runs and the daemon
//             is not stopping; 503 otherwise

#include <cstdint>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "als/runtime/http_server.hpp"
#include "als/tracker/dds_tracker.hpp"

namespace als::tracker {

class OperatorEndpoints {
 public:
  static constexpr double kStallS = 1.0;  //!< heartbeat unmoved this long: not healthy [s]

  //! Listens at once (throws naming the address); serves while io runs.
  OperatorEndpoints(boost::asio::io_context& io, const runtime::HttpSettings& settings, const Tracker& tracker);

  std::uint16_t port() const noexcept { return server_.port(); }
  //! /readyz answers 503 from now on; the listener closes.
  void stop();

  //! The /metrics text (also for tests).
  std::string metrics() const;

 private:
  runtime::HttpResponse handle(const runtime::HttpRequest& req) const;
  void watch_heartbeat();
  double heartbeat_age_s() const;

  const Tracker& tracker_;
  boost::asio::steady_timer beat_timer_;
  std::uint64_t last_beat_{0};
  std::int64_t beat_moved_ns_{0};
  bool stopping_{false};
  runtime::HttpServer server_;
};

}  // namespace als::tracker
