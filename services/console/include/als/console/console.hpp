#pragma once
// als-console: the operator's live view. A DDS participant (the monitor
// identity: read-only) subscribes to the radar, command, plan, status and
// truth topics on a thread of its own; its samples become JSON and go, on
// the Asio thread, to every WebSocket client subscribed to their channel
// (the Foxglove WebSocket protocol: the bundled page, Foxglove, Lichtblick).
// The same port serves the page, /metrics and /healthz.
//
// Nothing a client does can block the console: each client has a bounded
// queue (drop-oldest, counted), writes are asynchronous, a client that
// stops reading is cut off by the WebSocket timeouts, and the number of
// clients is capped. The console never writes to DDS, so it cannot slow
// the loop; its readers are best effort where the topic allows it.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "als/runtime/dds_settings.hpp"
#include "als/runtime/http_settings.hpp"

namespace als::console {

struct ConsoleSettings {
  std::uint64_t domain_id{0};
  runtime::SecuritySettings security{runtime::SecuritySettings::of("monitor")};
  runtime::HttpSettings http{};         //!< enabled is implied; port 8470 by default in als-console
  std::string web_root;                 //!< the page's files (index.html, console.js, vendor/)
  std::uint64_t max_clients{16};        //!< WebSocket clients at once
  std::uint64_t client_queue{8192};     //!< messages queued per client before the oldest are dropped
  double tracker_silent_s{3.0};         //!< no status this long: the tracker-silent alarm [s]
};

class Console {
 public:
  //! Joins DDS, loads the page, listens (each throws naming what failed).
  explicit Console(const ConsoleSettings& settings);
  ~Console();
  std::uint16_t port() const noexcept;
  //! Serves until stop() (from a signal handler's thread too).
  void run();
  void stop() noexcept;

  struct Counters {
    std::atomic<std::uint64_t> received{0};   //!< DDS samples taken
    std::atomic<std::uint64_t> sent{0};       //!< frames written to clients
    std::atomic<std::uint64_t> dropped{0};    //!< frames dropped, a client's queue full
    std::atomic<std::uint64_t> clients_total{0}, clients_refused{0};
    std::atomic<std::uint64_t> alarms{0};
    std::atomic<std::uint32_t> clients{0};
  };
  const Counters& counters() const noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace als::console
