// The operator's pieces that need no process: the Prometheus exposition and
// its histograms, the Foxglove WebSocket framing and client parser, the
// console's alarms, and the HTTP server's limits against a real socket.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include <boost/asio.hpp>

#include "als/console/alarms.hpp"
#include "als/console/foxglove.hpp"
#include "als/runtime/http_server.hpp"
#include "als/runtime/metrics.hpp"

namespace {

using als::runtime::BucketHistogram;
using als::runtime::Exposition;

TEST(BucketHistogram, CountsAreCumulativeWithUpperBoundsInclusive) {
  BucketHistogram h{1e-3, 2e-3};
  h.observe_ns(1'000'000);  // on the bound: in le="0.001"
  h.observe_ns(1'500'000);
  h.observe_ns(5'000'000);  // +Inf
  h.observe_ns(-5);         // clock step: counted as 0
  const auto s = h.snapshot();
  ASSERT_EQ(s.cumulative.size(), 3U);
  EXPECT_EQ(s.cumulative[0], 2U);
  EXPECT_EQ(s.cumulative[1], 3U);
  EXPECT_EQ(s.cumulative[2], 4U);
  EXPECT_EQ(s.count, 4U);
  EXPECT_NEAR(s.sum_s, 7.5e-3, 1e-12);
}

TEST(BucketHistogram, RefusesBoundsThatDoNotIncrease) {
  EXPECT_THROW((BucketHistogram{1e-3, 1e-3}), std::invalid_argument);
}

TEST(Exposition, WritesTheTextFormat) {
  Exposition e;
  e.counter("als_x_total", "Things.\nCounted \\ here.", 3);
  e.family("als_y", "gauge", "Labelled.");
  e.sample("als_y", {{"aircraft_id", "7"}, {"reason", "a\"b\\c\nd"}}, 0.25);
  BucketHistogram h{0.5};
  h.observe_ns(100);
  e.family("als_h_seconds", "histogram", "H.");
  e.histogram("als_h_seconds", {{"k", "v"}}, h.snapshot());
  EXPECT_EQ(e.text(),
            "# HELP als_x_total Things.\\nCounted \\\\ here.\n# TYPE als_x_total counter\nals_x_total 3\n"
            "# HELP als_y Labelled.\n# TYPE als_y gauge\nals_y{aircraft_id=\"7\",reason=\"a\\\"b\\\\c\\nd\"} 0.25\n"
            "# HELP als_h_seconds H.\n# TYPE als_h_seconds histogram\n"
            "als_h_seconds_bucket{k=\"v\",le=\"0.5\"} 1\nals_h_seconds_bucket{k=\"v\",le=\"+Inf\"} 1\n"
            "als_h_seconds_sum{k=\"v\"} 1e-07\nals_h_seconds_count{k=\"v\"} 1\n");
}

TEST(Exposition, NumbersReadBackExactly) {
  EXPECT_EQ(als::runtime::prometheus_number(5e-5), "5e-05");
  EXPECT_EQ(als::runtime::prometheus_number(123456789012.0), "123456789012");
  EXPECT_EQ(als::runtime::prometheus_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(als::runtime::prometheus_number(1.0 / 0.0), "+Inf");
}

namespace fox = als::console::foxglove;

TEST(Foxglove, MessageDataIsOpcodeSubscriptionTimeThenPayload) {
  const auto f = fox::message_data(0x01020304U, 0x1122334455667788ULL, "{}");
  ASSERT_EQ(f.size(), 15U);
  const std::array<unsigned char, 13> head{0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11};
  EXPECT_EQ(std::memcmp(f.data(), head.data(), head.size()), 0);
  EXPECT_EQ(f.substr(13), "{}");
}

TEST(Foxglove, ParsesSubscribeAndUnsubscribe) {
  const auto s = fox::parse_client(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":9,"channelId":1}]})");
  const auto* sub = std::get_if<fox::Subscribe>(&s);
  ASSERT_NE(sub, nullptr);
  ASSERT_EQ(sub->subscriptions.size(), 2U);
  EXPECT_EQ(sub->subscriptions[1], (std::pair<std::uint32_t, std::uint32_t>{9, 1}));
  const auto u = fox::parse_client(R"({"op":"unsubscribe","subscriptionIds":[0,9]})");
  ASSERT_NE(std::get_if<fox::Unsubscribe>(&u), nullptr);
  const auto other = fox::parse_client(R"({"op":"getParameters","parameterNames":[]})");
  EXPECT_NE(std::get_if<fox::Ignored>(&other), nullptr);
}

TEST(Foxglove, NamesWhatIsWrongWithABadMessage) {
  for (const char* bad : {"not json", "[1,2]", R"({"nop":1})", R"({"op":"subscribe"})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":["x"]})"}) {
    const auto m = fox::parse_client(bad);
    const auto* invalid = std::get_if<fox::Invalid>(&m);
    ASSERT_NE(invalid, nullptr) << bad;
    EXPECT_FALSE(invalid->why.empty()) << bad;
  }
}

als_wire_PitchCommand command(std::uint32_t id, als_wire_TrackState state) {
  als_wire_PitchCommand c{};
  c.aircraft_id = id;
  c.state = state;
  return c;
}

TEST(AlarmWatch, RaisesCoastingLostAndRecoveryOnce) {
  als::console::AlarmWatch w;
  EXPECT_TRUE(w.on_command(command(1, als_wire_TRACK_TRACKING)).empty());
  EXPECT_TRUE(w.on_command(command(1, als_wire_TRACK_TRACKING)).empty());
  auto a = w.on_command(command(1, als_wire_TRACK_COASTING));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].kind, "coasting");
  EXPECT_TRUE(w.on_command(command(1, als_wire_TRACK_COASTING)).empty());
  a = w.on_command(command(1, als_wire_TRACK_LOST));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].level, "error");
  a = w.on_command(command(1, als_wire_TRACK_ACQUIRING));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].kind, "recovered");
}

TEST(AlarmWatch, RaisesRejectionsByReasonAndASilentTracker) {
  als::console::AlarmWatch w;
  als_wire_AircraftStatus a{};
  a.aircraft_id = 4;
  als_wire_TrackerStatus s{};
  s.aircraft._buffer = &a;
  s.aircraft._length = 1;
  a.samples_by_fate[2] = 5;  // already there at the first status: no alarm
  EXPECT_TRUE(w.on_status(s, 1).empty());
  a.samples_by_fate[2] = 7;
  a.samples_by_fate[4] = 1;
  const auto r = w.on_status(s, 2);
  ASSERT_EQ(r.size(), 1U);
  EXPECT_EQ(r[0].kind, "rejected");
  EXPECT_NE(r[0].message.find("3 radar sample(s) rejected (2 non-finite, 1 stale)"), std::string::npos) << r[0].message;
  EXPECT_TRUE(w.on_tick(1000, 5000).empty());
  ASSERT_EQ(w.on_tick(6000, 5000).size(), 1U);
  EXPECT_TRUE(w.on_tick(9000, 5000).empty());  // once
  const auto back = w.on_status(s, 10000);
  ASSERT_EQ(back.size(), 1U);
  EXPECT_EQ(back[0].kind, "tracker-back");
}

// The server against a real socket: answers, refuses, and cuts off.
class HttpServerTest : public ::testing::Test {
 protected:
  void start(als::runtime::HttpSettings s) {
    s.enabled = true;
    server_.emplace(io_, s, [](const als::runtime::HttpRequest& r) {
      return als::runtime::HttpResponse{200, "text/plain", std::string(r.target()) + "\n"};
    });
    thread_ = std::thread([this] { io_.run(); });
  }
  void TearDown() override {
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }
  std::string exchange(const std::string& request) {
    boost::asio::io_context io;
    boost::asio::ip::tcp::socket sock(io);
    sock.connect({boost::asio::ip::make_address("127.0.0.1"), server_->port()});
    boost::asio::write(sock, boost::asio::buffer(request));
    std::string reply;
    boost::system::error_code ec;
    std::array<char, 4096> buf{};
    for (;;) {
      const auto n = sock.read_some(boost::asio::buffer(buf), ec);
      if (ec) break;
      reply.append(buf.data(), n);
    }
    return reply;
  }
  boost::asio::io_context io_;
  std::optional<als::runtime::HttpServer> server_;
  std::thread thread_;
};

TEST_F(HttpServerTest, AnswersAndRefusesByTheLimits) {
  als::runtime::HttpSettings s;
  s.max_header_bytes = 1024;
  s.max_body_bytes = 16;
  start(s);
  EXPECT_EQ(exchange("GET /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n").substr(0, 15), "HTTP/1.1 200 OK");
  EXPECT_EQ(exchange("GET / HTTP/1.1\r\nX: " + std::string(2000, 'a') + "\r\n\r\n").substr(0, 12), "HTTP/1.1 431");
  EXPECT_EQ(exchange("PUT / HTTP/1.1\r\nContent-Length: 17\r\n\r\n").substr(0, 12), "HTTP/1.1 413");
  EXPECT_EQ(exchange("DELETE / HTTP/1.1\r\nConnection: close\r\n\r\n").substr(0, 12), "HTTP/1.1 405");
  EXPECT_EQ(exchange("\x01\x02 garbage\r\n\r\n").substr(0, 12), "HTTP/1.1 400");
  EXPECT_EQ(server_->counters().bad_requests.load(), 3U);
}

TEST_F(HttpServerTest, CutsOffARequestThatNeverEnds) {
  als::runtime::HttpSettings s;
  s.request_timeout_s = 0.2;
  start(s);
  EXPECT_EQ(exchange("GET / HTTP/1.1\r\nHost: x\r\n"), "");  // no blank line: closed at the timeout
  // The socket closes on the timer; the count follows on the server's thread.
  for (int i = 0; i < 200 && server_->counters().timeouts.load() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(server_->counters().timeouts.load(), 1U);
}

TEST(HttpServer, NamesTheAddressItCannotListenOn) {
  boost::asio::io_context io;
  als::runtime::HttpSettings s;
  s.address = "192.0.2.1";  // TEST-NET-1: not this host's
  try {
    als::runtime::HttpServer server(io, s, {});
    FAIL() << "listened on a foreign address";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 192.0.2.1:0"), std::string::npos) << e.what();
  }
}

}  // namespace
