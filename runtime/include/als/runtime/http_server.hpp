#pragma once
// A small HTTP/1.1 server (Boost.Beast) for the operator's endpoints:
// /metrics, /healthz, /readyz, a console's page and its WebSocket. It runs on
// the io_context it is given (a daemon's Asio thread, never a real-time
// thread) and defends itself against the clients it may meet:
//   - a request's header is at most max_header_bytes, its body at most
//     max_body_bytes (the parser refuses more: 431 or 413, then close);
//   - a request must arrive whole within request_timeout_s of its first
//     byte being awaited (a client that sends one byte a second is cut off);
//     an idle keep-alive connection is closed after idle_timeout_s;
//   - at most max_connections at once: one more is accepted and closed at
//     once (counted), so a flood cannot exhaust descriptors;
//   - a response must drain within request_timeout_s (a client that never
//     reads is cut off).
// Every refusal is counted (counters()), for /metrics.

#include <boost/asio/io_context.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "als/runtime/http_settings.hpp"

namespace als::runtime {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;

//! The request's path, without its query string.
std::string_view request_path(const HttpRequest& req) noexcept;

struct HttpResponse {
  unsigned status{200};
  std::string content_type{"text/plain; charset=utf-8"};
  std::string body;
};

class HttpServer {
 public:
  //! A GET or HEAD request's answer; called on the io_context's thread.
  using Handler = std::function<HttpResponse(const HttpRequest&)>;
  //! Takes over a connection that asked for a WebSocket upgrade (the stream
  //! with its timeouts off, and the request to accept).
  using Upgrade = std::function<void(boost::beast::tcp_stream&&, HttpRequest&&)>;

  //! Binds and listens at once (throws std::runtime_error naming the
  //! address on failure); serves once io runs.
  HttpServer(boost::asio::io_context& io, const HttpSettings& settings, Handler handler, Upgrade upgrade = {});
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  std::uint16_t port() const noexcept { return port_; }
  //! Stops accepting (on the io_context's thread); open connections end with it.
  void stop();

  struct Counters {
    std::atomic<std::uint64_t> accepted{0}, refused{0}, requests{0}, bad_requests{0}, timeouts{0}, upgrades{0};
    std::atomic<std::uint32_t> open{0};
  };
  const Counters& counters() const noexcept;

  //! The server's counters as /metrics families (als_http_*).
  void write_metrics(class Exposition& e) const;

  struct State;

 private:
  void accept();
  std::shared_ptr<State> state_;
  std::uint16_t port_{0};
};

}  // namespace als::runtime
