#include "als/sim/metrics_endpoint.hpp"

#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include "als/runtime/http_server.hpp"
#include "als/runtime/realtime.hpp"

namespace als::sim {

std::string render_metrics(const Simulator::Metrics& m) {
  runtime::Exposition e;
  runtime::write_build_info(e, "als-sim");
  e.gauge("als_sim_aircraft", "Simulated aircraft.", static_cast<double>(m.aircraft.load()));
  e.counter("als_sim_samples_sent_total", "Radar samples written (duplicates included).",
            static_cast<double>(m.samples_sent.load()));
  e.counter("als_sim_commands_received_total", "Pitch commands taken for the simulated aircraft.",
            static_cast<double>(m.commands_taken.load()));
  e.counter("als_sim_commands_late_total", "Commands that answered a sample after the next one had left.",
            static_cast<double>(m.late_commands.load()));
  e.family("als_sim_round_trip_seconds", "histogram",
           "Radar sample written to the pitch command that answers it, on the simulator's clock.");
  e.histogram("als_sim_round_trip_seconds", {}, m.round_trip.snapshot());
  e.family("als_sim_publish_lateness_seconds", "histogram",
           "Real time: how late each sample left after its absolute deadline.");
  e.histogram("als_sim_publish_lateness_seconds", {}, m.lateness.snapshot());
  return e.text();
}

struct MetricsEndpoint::Impl {
  Impl(const runtime::HttpSettings& s, const Simulator::Metrics& m)
      : work(io.get_executor()), server(io, s, [&m](const runtime::HttpRequest& req) -> runtime::HttpResponse {
          if (runtime::request_path(req) == "/metrics")
            return {200, runtime::Exposition::kContentType, render_metrics(m)};
          return {404, "text/plain; charset=utf-8", "not found; try /metrics\n"};
        }) {
    thread = std::thread([this] {
      runtime::leave_realtime();  // scrapes never compete with the real-time loop
      io.run();
    });
  }
  ~Impl() {
    io.stop();
    thread.join();
  }
  boost::asio::io_context io;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work;
  runtime::HttpServer server;
  std::thread thread;
};

MetricsEndpoint::MetricsEndpoint(const runtime::HttpSettings& settings, const Simulator::Metrics& metrics)
    : impl_(std::make_unique<Impl>(settings, metrics)) {}
MetricsEndpoint::~MetricsEndpoint() = default;
std::uint16_t MetricsEndpoint::port() const noexcept { return impl_->server.port(); }

}  // namespace als::sim
