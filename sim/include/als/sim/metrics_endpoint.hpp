#pragma once
// als-sim's /metrics (Prometheus text) on an Asio thread of its own: the
// round trip and publish-lateness histograms and the sample and command
// counts, read from the simulator's wait-free figures.

#include <memory>

#include "als/runtime/http_settings.hpp"
#include "als/sim/simulator.hpp"

namespace als::sim {

//! The /metrics text for these figures.
std::string render_metrics(const Simulator::Metrics& m);

class MetricsEndpoint {
 public:
  //! Listens at once (throws naming the address) and serves on its own thread.
  MetricsEndpoint(const runtime::HttpSettings& settings, const Simulator::Metrics& metrics);
  ~MetricsEndpoint();
  std::uint16_t port() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace als::sim
