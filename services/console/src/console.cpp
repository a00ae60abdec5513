#include "als/console/console.hpp"

#include <array>
#include <chrono>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <spdlog/spdlog.h>

#include "als/console/alarms.hpp"
#include "als/console/foxglove.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/http_server.hpp"
#include "als/runtime/metrics.hpp"
#include "als/runtime/wire_json.hpp"
#include "als/version.hpp"
#include "als_dds/topics.hpp"

namespace als::console {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using nlohmann::json;

namespace {

enum ChannelId : std::uint32_t {
  kRadar = 1, kCommand, kPlan, kStatus, kTruth, kAlarm, kAirData, kLateral, kBank, kChannels = kBank
};

std::vector<foxglove::Channel> make_channels() {
  const json alarm = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                      {"title", "als.console.Alarm"},
                      {"type", "object"},
                      {"properties",
                       {{"aircraft_id", {{"type", "integer"}}},
                        {"level", {{"type", "string"}, {"enum", {"info", "warning", "error"}}}},
                        {"kind", {{"type", "string"}}},
                        {"message", {{"type", "string"}}}}},
                      {"required", {"aircraft_id", "level", "kind", "message"}}};
  return {{kRadar, dds::kRadarTopic, "als.wire.RadarSample", runtime::radar_sample_schema()},
          {kCommand, dds::kCommandTopic, "als.wire.PitchCommand", runtime::pitch_command_schema()},
          {kPlan, dds::kPlanTopic, "als.wire.ApproachPlan", runtime::approach_plan_schema()},
          {kStatus, dds::kStatusTopic, "als.wire.TrackerStatus", runtime::tracker_status_schema()},
          {kTruth, dds::kTruthTopic, "als.wire.AircraftTruth", runtime::aircraft_truth_schema()},
          {kAlarm, "als_console_alarm", "als.console.Alarm", alarm},
          {kAirData, dds::kAirDataTopic, "als.wire.AircraftAirData", runtime::aircraft_air_data_schema()},
          {kLateral, dds::kLateralTopic, "als.wire.LateralSample", runtime::lateral_sample_schema()},
          {kBank, dds::kBankTopic, "als.wire.BankCommand", runtime::bank_command_schema()}};
}

const char* kChannelNames[kChannels + 1] = {"",      "radar",    "command", "plan", "status",
                                            "truth", "alarm",    "air_data", "lateral", "bank"};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the console page's file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

dds::Qos best_effort(dds::Qos q) {
  q.best_effort();
  return q;
}

}  // namespace

// Members of Console::Impl: named, not anonymous, since Impl itself has
// external linkage.
namespace detail {

struct Outgoing {
  std::uint32_t channel{0};
  std::uint64_t receive_ns{0};
  std::shared_ptr<const std::string> payload;
  //! plan: the aircraft; status: the tracker and page (the latest of each is kept for new subscribers)
  std::uint64_t key{0};
};

struct WebFile {
  std::string content_type;
  std::string body;
};

}  // namespace detail
using detail::Outgoing;
using detail::WebFile;

class Client;

struct Console::Impl {
  explicit Impl(const ConsoleSettings& settings);
  ~Impl();

  void dds_loop();
  void publish(std::vector<Outgoing> batch);  // on the io thread
  runtime::HttpResponse handle(const runtime::HttpRequest& req);
  void upgrade(beast::tcp_stream&& stream, runtime::HttpRequest&& req);
  std::string metrics() const;

  ConsoleSettings s;
  net::io_context io;
  net::executor_work_guard<net::io_context::executor_type> work{io.get_executor()};
  dds::Participant participant;
  dds::Topics topics;
  dds::Topic<als_wire_AircraftTruth> truth_topic;
  dds::Reader<als_wire_RadarSample> radar;
  dds::Reader<als_wire_PitchCommand> command;
  dds::Reader<als_wire_ApproachPlan> plan;
  dds::Reader<als_wire_TrackerStatus> status;
  dds::Reader<als_wire_AircraftTruth> truth;
  std::optional<dds::TopicReader<als_wire_AircraftAirData>> air_data;  // none where the grants predate it
  std::optional<dds::TopicReader<als_wire_LateralSample>> lateral;      // the lateral axis's (the same)
  std::optional<dds::TopicReader<als_wire_BankCommand>> bank;
  dds::GuardCondition stop_guard;
  dds::ReadCondition radar_ready, command_ready, plan_ready, status_ready, truth_ready;
  dds::WaitSet waitset;
  std::vector<foxglove::Channel> channels = make_channels();
  std::string advertise = foxglove::advertise(channels);
  std::string session_id = std::to_string(dds_time());
  std::map<std::string, WebFile, std::less<>> files;
  std::set<std::shared_ptr<Client>> clients;  // io thread only
  std::map<std::uint32_t, std::map<std::uint64_t, Outgoing>> latched;  // io thread: channel -> key -> latest
  Counters counters;
  std::array<std::atomic<std::uint64_t>, kChannels + 1> received_by_channel{};
  std::atomic<std::uint64_t> dds_beat{0};
  std::atomic<bool> stopping{false};
  std::optional<runtime::HttpServer> server;
  std::thread dds_thread;
};

// One WebSocket client: Foxglove's subscribe/unsubscribe in, message data out
// through a bounded queue.
class Client : public std::enable_shared_from_this<Client> {
 public:
  Client(beast::tcp_stream&& stream, Console::Impl& hub) : ws_(std::move(stream)), hub_(hub) {}

  void start(runtime::HttpRequest req) {
    std::string protocol;
    if (const auto asked = req[http::field::sec_websocket_protocol]; asked.find(foxglove::kSubprotocol) != beast::string_view::npos)
      protocol = foxglove::kSubprotocol;
    ws_.set_option(websocket::stream_base::decorator([protocol](websocket::response_type& res) {
      res.set(http::field::server, "als-console");
      if (!protocol.empty()) res.set(http::field::sec_websocket_protocol, protocol);
    }));
    websocket::stream_base::timeout t{};
    t.handshake_timeout = std::chrono::seconds(10);
    t.idle_timeout = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(hub_.s.http.idle_timeout_s));
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(64 * 1024);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->gone();
      self->open_ = true;
      self->push(std::make_shared<const std::string>(foxglove::server_info(
                     "als-console " + std::string(kVersion), self->hub_.session_id,
                     {{"dds_domain", std::to_string(self->hub_.s.domain_id)}})),
                 true);
      self->push(std::make_shared<const std::string>(self->hub_.advertise), true);
      self->read_next();
    });
  }

  void deliver(const Outgoing& m) {
    if (!open_) return;
    const auto it = by_channel_.find(m.channel);
    if (it == by_channel_.end()) return;
    push(std::make_shared<const std::string>(foxglove::message_data(it->second, m.receive_ns, *m.payload)), false);
  }

  void close() {
    if (!open_) return;
    open_ = false;
    ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {});
  }

 private:
  struct Frame {
    std::shared_ptr<const std::string> data;
    bool text{false};
  };

  void push(std::shared_ptr<const std::string> data, bool text) {
    if (queue_.size() >= hub_.s.client_queue) {
      queue_.pop_front();  // drop-oldest: a slow client sees the newest
      hub_.counters.dropped.fetch_add(1, std::memory_order_relaxed);
    }
    queue_.push_back({std::move(data), text});
    if (!writing_) write_next();
  }

  void write_next() {
    if (queue_.empty() || !open_) {
      writing_ = false;
      return;
    }
    writing_ = true;
    current_ = std::move(queue_.front());
    queue_.pop_front();
    ws_.text(current_.text);
    ws_.async_write(net::buffer(*current_.data), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->gone();
      self->hub_.counters.sent.fetch_add(1, std::memory_order_relaxed);
      self->write_next();
    });
  }

  void read_next() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->gone();
      if (self->ws_.got_text()) self->on_message(beast::buffers_to_string(self->in_.data()));
      self->in_.consume(self->in_.size());
      self->read_next();
    });
  }

  void on_message(const std::string& text) {
    const auto msg = foxglove::parse_client(text);
    if (const auto* sub = std::get_if<foxglove::Subscribe>(&msg)) {
      for (const auto& [id, channel] : sub->subscriptions) {
        if (channel == 0 || channel > kChannels) {
          push(std::make_shared<const std::string>(
                   foxglove::status(1, "no channel " + std::to_string(channel) + " to subscribe to")),
               true);
          continue;
        }
        if (subs_.count(id) != 0) {
          push(std::make_shared<const std::string>(
                   foxglove::status(1, "subscription id " + std::to_string(id) + " is in use")),
               true);
          continue;
        }
        if (const auto old = by_channel_.find(channel); old != by_channel_.end()) subs_.erase(old->second);
        subs_[id] = channel;
        by_channel_[channel] = id;
        // Plans and status change rarely: a new subscriber gets the latest at once.
        if (const auto it = hub_.latched.find(channel); it != hub_.latched.end())
          for (const auto& [key, m] : it->second) deliver(m);
      }
    } else if (const auto* unsub = std::get_if<foxglove::Unsubscribe>(&msg)) {
      for (const auto id : unsub->subscription_ids)
        if (const auto it = subs_.find(id); it != subs_.end()) {
          by_channel_.erase(it->second);
          subs_.erase(it);
        }
    } else if (const auto* bad = std::get_if<foxglove::Invalid>(&msg)) {
      push(std::make_shared<const std::string>(foxglove::status(2, "invalid message: " + bad->why)), true);
    }
  }

  void gone() {
    open_ = false;
    if (hub_.clients.erase(shared_from_this()) > 0) hub_.counters.clients.fetch_sub(1, std::memory_order_relaxed);
  }

  websocket::stream<beast::tcp_stream> ws_;
  Console::Impl& hub_;
  beast::flat_buffer in_;
  std::deque<Frame> queue_;
  Frame current_;
  bool writing_{false};
  bool open_{false};
  std::map<std::uint32_t, std::uint32_t> subs_;        // subscription id -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel -> subscription id
};

Console::Impl::Impl(const ConsoleSettings& settings)
    : s(settings),
      participant(runtime::open_participant(settings.domain_id, settings.security, "als-console")),
      topics(participant, true),
      truth_topic(participant, dds::truth_qos()),
      // A monitor never pushes back on a writer: best effort wherever the
      // topic's writers allow a best-effort reader to match.
      // Every partition: a sharded fleet's aircraft are in their shards'.
      radar(participant, topics.radar, best_effort(dds::radar_qos(true)).partitions(dds::every_partition())),
      command(participant, topics.command, best_effort(dds::command_qos()).partitions(dds::every_partition())),
      plan(participant, topics.plan, dds::plan_qos().partitions(dds::every_partition())),
      status(participant, topics.status, best_effort(dds::status_qos())),
      truth(participant, truth_topic, dds::truth_qos()),
      stop_guard(participant),
      radar_ready(radar),
      command_ready(command),
      plan_ready(plan),
      status_ready(status),
      truth_ready(truth),
      waitset(participant) {
  waitset.attach(stop_guard, 0);
  waitset.attach(radar_ready, kRadar);
  waitset.attach(command_ready, kCommand);
  waitset.attach(plan_ready, kPlan);
  waitset.attach(status_ready, kStatus);
  waitset.attach(truth_ready, kTruth);
  try {
    air_data.emplace(participant, dds::air_data_qos());
    waitset.attach(air_data->ready, kAirData);
  } catch (const dds::Error& e) {
    if (!dds::not_permitted(e)) throw;
    spdlog::warn("als-console: the permissions do not grant {}: no airspeed shown (als-pki issues grants with it)",
                 dds::kAirDataTopic);
  }
  try {
    lateral.emplace(participant, dds::radar_qos(true),
                    best_effort(dds::radar_qos(true)).partitions(dds::every_partition()));
    bank.emplace(participant, dds::command_qos(), best_effort(dds::command_qos()).partitions(dds::every_partition()));
    waitset.attach(lateral->ready, kLateral);
    waitset.attach(bank->ready, kBank);
  } catch (const dds::Error& e) {
    if (!dds::not_permitted(e)) throw;
    lateral.reset();
    bank.reset();
    spdlog::warn("als-console: the permissions do not grant {} and {}: no plan view (als-pki issues grants with them)",
                 dds::kLateralTopic, dds::kBankTopic);
  }
  const std::pair<const char*, const char*> page[] = {
      {"/index.html", "text/html; charset=utf-8"},
      {"/console.js", "text/javascript; charset=utf-8"},
      {"/console.css", "text/css; charset=utf-8"},
      {"/vendor/uplot/uPlot.iife.min.js", "text/javascript; charset=utf-8"},
      {"/vendor/uplot/uPlot.min.css", "text/css; charset=utf-8"},
      {"/vendor/uplot/LICENSE", "text/plain; charset=utf-8"}};
  for (const auto& [path, type] : page) files[path] = {type, read_file(s.web_root + path)};
  files["/"] = files["/index.html"];
  server.emplace(
      io, s.http, [this](const runtime::HttpRequest& r) { return handle(r); },
      [this](beast::tcp_stream&& stream, runtime::HttpRequest&& req) { upgrade(std::move(stream), std::move(req)); });
  dds_thread = std::thread([this] { dds_loop(); });
}

Console::Impl::~Impl() {
  stopping = true;
  stop_guard.trigger();
  if (dds_thread.joinable()) dds_thread.join();
}

void Console::Impl::dds_loop() {
  AlarmWatch alarms;
  std::array<dds_attach_t, 10> triggered{};
  const std::int64_t silent_ns = to_ns(s.tracker_silent_s);
  while (!stopping.load(std::memory_order_relaxed)) {
    waitset.wait(to_ns(0.1), triggered);
    dds_beat.fetch_add(1, std::memory_order_relaxed);
    std::vector<Outgoing> batch;
    const auto now_wall = static_cast<std::uint64_t>(dds_time());
    const auto add = [&](std::uint32_t channel, const json& j) {
      const std::uint64_t key = channel == kPlan ? j["aircraft_id"].get<std::uint64_t>()
                                : channel == kStatus
                                    ? j["tracker_id"].get<std::uint64_t>() << 32 | j["page"].get<std::uint64_t>()
                                    : 0;
      batch.push_back({channel, now_wall, std::make_shared<const std::string>(j.dump()), key});
      received_by_channel[channel].fetch_add(1, std::memory_order_relaxed);
    };
    const auto raise = [&](const std::vector<Alarm>& list) {
      for (const auto& a : list) {
        add(kAlarm, {{"aircraft_id", a.aircraft_id}, {"level", a.level}, {"kind", a.kind}, {"message", a.message}});
        counters.alarms.fetch_add(1, std::memory_order_relaxed);
      }
    };
    const auto drain = [&](auto& reader, std::uint32_t channel, auto&& also) {
      for (int guard = 0; guard < 256; ++guard) {
        const auto n = reader.take_loaned([&](const auto& sample, const dds_sample_info_t& info) {
          if (!info.valid_data) return;
          counters.received.fetch_add(1, std::memory_order_relaxed);
          add(channel, runtime::to_json(sample));
          also(sample);
        });
        if (n == 0) break;
      }
    };
    const auto nothing = [](const auto&) {};
    drain(radar, kRadar, nothing);
    drain(truth, kTruth, nothing);
    if (air_data) drain(air_data->reader, kAirData, nothing);
    if (lateral) drain(lateral->reader, kLateral, nothing);
    if (bank) drain(bank->reader, kBank, nothing);
    drain(command, kCommand, [&](const als_wire_PitchCommand& c) { raise(alarms.on_command(c)); });
    drain(plan, kPlan, nothing);
    drain(status, kStatus, [&](const als_wire_TrackerStatus& st) { raise(alarms.on_status(st, runtime::monotonic_ns())); });
    raise(alarms.on_tick(runtime::monotonic_ns(), silent_ns));
    if (!batch.empty()) net::post(io, [this, b = std::move(batch)]() mutable { publish(std::move(b)); });
  }
}

void Console::Impl::publish(std::vector<Outgoing> batch) {
  const auto snapshot = clients;  // a client that fails while written to leaves the set
  for (const auto& m : batch) {
    if (m.channel == kPlan || m.channel == kStatus) latched[m.channel][m.key] = m;
    for (const auto& c : snapshot) c->deliver(m);
  }
}

void Console::Impl::upgrade(beast::tcp_stream&& stream, runtime::HttpRequest&& req) {
  if (clients.size() >= s.max_clients) {
    counters.clients_refused.fetch_add(1, std::memory_order_relaxed);
    beast::error_code ignored;
    stream.socket().close(ignored);
    return;
  }
  auto c = std::make_shared<Client>(std::move(stream), *this);
  clients.insert(c);
  counters.clients.fetch_add(1, std::memory_order_relaxed);
  counters.clients_total.fetch_add(1, std::memory_order_relaxed);
  c->start(std::move(req));
}

runtime::HttpResponse Console::Impl::handle(const runtime::HttpRequest& req) {
  const auto path = runtime::request_path(req);
  if (path == "/metrics") return {200, runtime::Exposition::kContentType, metrics()};
  if (path == "/healthz") return {200, "text/plain; charset=utf-8", "ok\n"};
  if (const auto it = files.find(path); it != files.end()) return {200, it->second.content_type, it->second.body};
  return {404, "text/plain; charset=utf-8", "not found\n"};
}

std::string Console::Impl::metrics() const {
  runtime::Exposition e;
  runtime::write_build_info(e, "als-console");
  e.family("als_console_samples_received_total", "counter", "DDS samples taken, and alarms raised, by channel.");
  for (std::uint32_t k = 1; k <= kChannels; ++k)
    e.sample("als_console_samples_received_total", {{"channel", kChannelNames[k]}},
             static_cast<double>(received_by_channel[k].load()));
  e.counter("als_console_frames_sent_total", "WebSocket frames written to clients.",
            static_cast<double>(counters.sent.load()));
  e.counter("als_console_frames_dropped_total", "Frames dropped because a client's queue was full (drop-oldest).",
            static_cast<double>(counters.dropped.load()));
  e.gauge("als_console_clients", "WebSocket clients connected now.", static_cast<double>(counters.clients.load()));
  e.family("als_console_clients_total", "counter", "WebSocket clients, by what became of them.");
  e.sample("als_console_clients_total", {{"result", "accepted"}}, static_cast<double>(counters.clients_total.load()));
  e.sample("als_console_clients_total", {{"result", "refused"}}, static_cast<double>(counters.clients_refused.load()));
  e.counter("als_console_alarms_total", "Alarms raised.", static_cast<double>(counters.alarms.load()));
  server->write_metrics(e);
  return e.text();
}

Console::Console(const ConsoleSettings& settings) : impl_(std::make_unique<Impl>(settings)) {}
Console::~Console() = default;
std::uint16_t Console::port() const noexcept { return impl_->server->port(); }
const Console::Counters& Console::counters() const noexcept { return impl_->counters; }

void Console::run() { impl_->io.run(); }

void Console::stop() noexcept {
  net::post(impl_->io, [i = impl_.get()] {
    i->stopping = true;
    i->stop_guard.trigger();
    i->server->stop();
    for (const auto& c : std::set<std::shared_ptr<Client>>(i->clients)) c->close();
    i->work.reset();
    i->io.stop();
  });
}

}  // namespace als::console
