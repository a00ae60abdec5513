#include "als/runtime/http_server.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/version.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "als/blocks/parameter_error.hpp"
#include "als/runtime/metrics.hpp"

namespace als::runtime {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::chrono::steady_clock::duration after(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

struct HttpServer::State {
  State(net::io_context& io, const HttpSettings& s, Handler h, Upgrade u)
      : acceptor(net::make_strand(io)), settings(s), handler(std::move(h)), upgrade(std::move(u)) {}
  tcp::acceptor acceptor;
  HttpSettings settings;
  Handler handler;
  Upgrade upgrade;
  Counters counters;
  bool stopped{false};
};

namespace {

// One connection: read a request (bounded, timed), answer it, repeat while
// the client keeps it alive.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket&& socket, std::shared_ptr<HttpServer::State> state)
      : stream_(std::move(socket)), state_(std::move(state)) {
    state_->counters.open.fetch_add(1, std::memory_order_relaxed);
  }
  ~Session() { state_->counters.open.fetch_sub(1, std::memory_order_relaxed); }

  void start() { read(state_->settings.request_timeout_s); }

 private:
  void read(double timeout_s) {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(state_->settings.max_header_bytes));
    parser_->body_limit(state_->settings.max_body_bytes);
    stream_.expires_after(after(timeout_s));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    auto& c = state_->counters;
    if (ec == http::error::end_of_stream || ec == net::error::connection_reset || ec == net::error::eof) return close();
    if (ec == beast::error::timeout) {
      c.timeouts.fetch_add(1, std::memory_order_relaxed);
      return;  // the stream is closed by its timer
    }
    if (ec) {
      c.bad_requests.fetch_add(1, std::memory_order_relaxed);
      if (ec == http::error::header_limit) return answer_error(431, "request header too large\n");
      if (ec == http::error::body_limit) return answer_error(413, "request body too large\n");
      if (ec.category() == beast::error_code(http::error::bad_method).category())
        return answer_error(400, "bad request: " + ec.message() + "\n");
      return close();
    }
    HttpRequest req = parser_->release();
    if (beast::websocket::is_upgrade(req) && state_->upgrade) {
      c.upgrades.fetch_add(1, std::memory_order_relaxed);
      stream_.expires_never();
      state_->upgrade(std::move(stream_), std::move(req));
      return;
    }
    c.requests.fetch_add(1, std::memory_order_relaxed);
    HttpResponse r;
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      r = {405, "text/plain; charset=utf-8", "only GET and HEAD\n"};
    } else {
      try {
        r = state_->handler(req);
      } catch (const std::exception& e) {
        r = {500, "text/plain; charset=utf-8", std::string("internal error: ") + e.what() + "\n"};
      }
    }
    respond(std::move(r), req.version(), req.keep_alive(), req.method() == http::verb::head);
  }

  void answer_error(unsigned status, std::string text) {
    respond({status, "text/plain; charset=utf-8", std::move(text)}, 11, false, false);
  }

  void respond(HttpResponse r, unsigned version, bool keep_alive, bool head) {
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(r.status), version);
    res->set(http::field::server, "als");
    res->set(http::field::content_type, r.content_type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(keep_alive);
    res->body() = std::move(r.body);
    res->prepare_payload();
    if (head) res->body().clear();
    stream_.expires_after(after(state_->settings.request_timeout_s));
    http::async_write(stream_, *res, [self = shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
      if (ec == beast::error::timeout) self->state_->counters.timeouts.fetch_add(1, std::memory_order_relaxed);
      if (ec) return;
      if (!keep_alive) return self->close();
      self->read(self->state_->settings.idle_timeout_s);
    });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<HttpServer::State> state_;
};

}  // namespace

HttpServer::HttpServer(net::io_context& io, const HttpSettings& settings, Handler handler, Upgrade upgrade)
    : state_(std::make_shared<State>(io, settings, std::move(handler), std::move(upgrade))) {
  const auto where = settings.address + ":" + std::to_string(settings.port);
  try {
    const tcp::endpoint endpoint(net::ip::make_address(settings.address), static_cast<std::uint16_t>(settings.port));
    auto& a = state_->acceptor;
    a.open(endpoint.protocol());
    a.set_option(net::socket_base::reuse_address(true));
    a.bind(endpoint);
    a.listen(net::socket_base::max_listen_connections);
    port_ = a.local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot listen on " + where + ": " + e.code().message());
  }
  accept();
}

HttpServer::~HttpServer() {
  beast::error_code ignored;
  state_->stopped = true;
  state_->acceptor.close(ignored);
}

const HttpServer::Counters& HttpServer::counters() const noexcept { return state_->counters; }

std::string_view request_path(const HttpRequest& req) noexcept {
  const auto target = req.target();
  return {target.data(), std::min(target.size(), target.find('?'))};
}

void HttpServer::write_metrics(Exposition& e) const {
  const auto& h = state_->counters;
  e.family("als_http_connections_total", "counter", "HTTP connections, by what became of them.");
  e.sample("als_http_connections_total", {{"result", "accepted"}}, static_cast<double>(h.accepted.load()));
  e.sample("als_http_connections_total", {{"result", "refused"}}, static_cast<double>(h.refused.load()));
  e.counter("als_http_requests_total", "HTTP requests answered.", static_cast<double>(h.requests.load()));
  e.counter("als_http_bad_requests_total", "HTTP requests refused as malformed or too large.",
            static_cast<double>(h.bad_requests.load()));
  e.counter("als_http_timeouts_total", "HTTP connections cut off by the request or idle timeout.",
            static_cast<double>(h.timeouts.load()));
  e.gauge("als_http_connections_open", "HTTP connections open now.", static_cast<double>(h.open.load()));
}

void HttpServer::stop() {
  net::post(state_->acceptor.get_executor(), [s = state_] {
    s->stopped = true;
    beast::error_code ignored;
    s->acceptor.close(ignored);
  });
}

void HttpServer::accept() {
  auto s = state_;
  s->acceptor.async_accept(net::make_strand(s->acceptor.get_executor()),
                           [this, s](beast::error_code ec, tcp::socket socket) {
                             if (s->stopped || ec == net::error::operation_aborted) return;
                             if (!ec) {
                               if (s->counters.open.load(std::memory_order_relaxed) >= s->settings.max_connections) {
                                 s->counters.refused.fetch_add(1, std::memory_order_relaxed);
                                 beast::error_code ignored;
                                 socket.close(ignored);
                               } else {
                                 s->counters.accepted.fetch_add(1, std::memory_order_relaxed);
                                 std::make_shared<Session>(std::move(socket), s)->start();
                               }
                             }
                             accept();
                           });
}

}  // namespace als::runtime
