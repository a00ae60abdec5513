#include "als/tracker/operator_endpoints.hpp"

#include <array>
#include <cctype>
#include <chrono>

#include "als/runtime/clock.hpp"
#include "als/runtime/metrics.hpp"

namespace als::tracker {
namespace {

using runtime::Exposition;
using runtime::Labels;

std::string state_label(std::size_t k) { return std::string(to_string(static_cast<TrackState>(k))); }
std::string fate_label(std::size_t k) { return std::string(to_string(static_cast<SampleFate>(k))); }

}  // namespace

OperatorEndpoints::OperatorEndpoints(boost::asio::io_context& io, const runtime::HttpSettings& settings,
                                     const Tracker& tracker)
    : tracker_(tracker),
      beat_timer_(io),
      beat_moved_ns_(runtime::monotonic_ns()),
      server_(io, settings, [this](const runtime::HttpRequest& r) { return handle(r); }) {
  watch_heartbeat();
}

void OperatorEndpoints::stop() {
  stopping_ = true;
  beat_timer_.cancel();
  server_.stop();
}

void OperatorEndpoints::watch_heartbeat() {
  const auto beat = tracker_.heartbeat();
  if (beat != last_beat_) {
    last_beat_ = beat;
    beat_moved_ns_ = runtime::monotonic_ns();
  }
  beat_timer_.expires_after(std::chrono::milliseconds(100));
  beat_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) watch_heartbeat();
  });
}

double OperatorEndpoints::heartbeat_age_s() const { return to_s(runtime::monotonic_ns() - beat_moved_ns_); }

runtime::HttpResponse OperatorEndpoints::handle(const runtime::HttpRequest& req) const {
  const auto path = runtime::request_path(req);
  if (path == "/metrics") return {200, Exposition::kContentType, metrics()};
  const double age = heartbeat_age_s();
  const bool beating = age < kStallS;
  char why[128];
  if (path == "/healthz") {
    std::snprintf(why, sizeof why, "%s: the real-time loop's heartbeat moved %.3f s ago\n",
                  beating ? "ok" : "stalled", age);
    return {beating ? 200U : 503U, "text/plain; charset=utf-8", why};
  }
  if (path == "/readyz") {
    const bool ready = beating && !stopping_;
    std::snprintf(why, sizeof why, "%s: DDS participant up, loop %s%s\n", ready ? "ready" : "not ready",
                  beating ? "running" : "stalled", stopping_ ? ", stopping" : "");
    return {ready ? 200U : 503U, "text/plain; charset=utf-8", why};
  }
  if (path == "/")
    return {200, "text/plain; charset=utf-8", "als-tracker: /metrics (Prometheus), /healthz, /readyz\n"};
  return {404, "text/plain; charset=utf-8", "not found; try /metrics, /healthz or /readyz\n"};
}

std::string OperatorEndpoints::metrics() const {
  const TrackerCore& core = tracker_.core();
  const auto t = core.totals();
  Exposition e;
  runtime::write_build_info(e, "als-tracker");

  e.counter("als_ticks_total", "Control ticks run (each makes one pitch command).", static_cast<double>(t.ticks));
  e.counter("als_tick_overruns_total", "Ticks whose compute time exceeded the control period.",
            static_cast<double>(t.overruns));
  e.counter("als_deadline_misses_total", "Coasting ticks released by a deadline (the sample was late or missing).",
            static_cast<double>(t.deadline_misses));
  e.counter("als_lost_ticks_total", "Commands made by the lost policy.", static_cast<double>(t.lost_ticks));
  e.counter("als_command_write_failures_total", "Pitch commands DDS refused to write.",
            static_cast<double>(t.write_failures));
  e.counter("als_radar_deadline_misses_total", "Radar instances silent past the requested DDS deadline.",
            static_cast<double>(tracker_.radar_deadline_misses()));
  e.counter("als_log_events_lost_total", "Events the real-time thread could not queue for the log.",
            static_cast<double>(t.events_lost));
  e.counter("als_tracks_dropped_total", "Tracks dropped after silence.", static_cast<double>(t.dropped));
  e.counter("als_tracks_retired_total", "Tracks retired by their radar's dispose.", static_cast<double>(t.retired));
  e.counter("als_disposes_refused_total", "Disposes by a writer that does not own the track.",
            static_cast<double>(t.disposes_refused));
  e.counter("als_radar_writers_gone_total",
            "Radar instances of a tracked aircraft left without a live writer (its owner gone).",
            static_cast<double>(t.writers_gone));
  e.counter("als_ledgers_reclaimed_total", "Aircraft ledgers reused for another aircraft after expiry.",
            static_cast<double>(t.ledgers_reclaimed));
  e.family("als_plans_total", "counter", "Approach plans by what became of them.");
  e.sample("als_plans_total", {{"result", "accepted"}}, static_cast<double>(t.plans_accepted));
  e.sample("als_plans_total", {{"result", "rejected"}}, static_cast<double>(t.plans_rejected));
  e.sample("als_plans_total", {{"result", "replaced"}}, static_cast<double>(t.plans_replaced));
  e.sample("als_plans_total", {{"result", "undecodable"}}, static_cast<double>(plans_undecodable()));
  e.family("als_dds_undecodable_total", "counter",
           "Samples DDS received and could not decode (another type of the same name, an enum value outside "
           "its enum), by topic: dropped before any reader.");
  for (const auto& in : kInputTopics)
    e.sample("als_dds_undecodable_total", {{"topic", in.topic}}, static_cast<double>(dds::undecodable(in.topic).count));

  // Samples: received = used + superseded + rejected, exactly (prefix
  // als_samples_ for the radar's, als_lateral_samples_ for the lateral axis's).
  const auto sample_families = [&](const std::string& prefix, const std::string& what, const SampleLedger& l) {
    std::string lower = what;
    lower[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lower[0])));
    e.counter(prefix + "received_total", what + " taken from DDS, every aircraft and the unattributed.",
              static_cast<double>(l.received));
    e.counter(prefix + "used_total", what + " fed to a tracking filter.", static_cast<double>(l.of(SampleFate::kUsed)));
    e.counter(prefix + "superseded_total", "Valid " + lower + " whose slot had already been coasted over.",
              static_cast<double>(l.of(SampleFate::kSuperseded)));
    e.family(prefix + "rejected_total", "counter", what + " refused before any filter, by reason.");
    for (std::size_t k = 2; k < kSampleFates; ++k)
      e.sample(prefix + "rejected_total", {{"reason", fate_label(k)}}, static_cast<double>(l.by_fate[k]));
  };
  sample_families("als_samples_", "Radar samples", t.samples);

  // Per aircraft (ledgers in use).
  std::vector<std::pair<std::string, SampleLedger>> per;
  std::array<double, kTrackStates> commands{}, tracks{};
  std::vector<std::pair<std::string, std::array<double, kTrackStates>>> per_commands;
  const auto add_commands = [&](const AircraftLedger& l) {
    std::array<double, kTrackStates> c{};
    for (std::size_t k = 0; k < kTrackStates; ++k) {
      c[k] = static_cast<double>(l.commands_by_state[k].load(std::memory_order_relaxed));
      commands[k] += c[k];
    }
    return c;
  };
  for (const auto& l : core.ledgers()) {
    if (!l.in_use.load(std::memory_order_acquire)) continue;
    const auto id = std::to_string(l.aircraft_id.load(std::memory_order_relaxed));
    per.emplace_back(id, l.snapshot());
    per_commands.emplace_back(id, add_commands(l));
    if (l.active.load(std::memory_order_relaxed))
      tracks[static_cast<std::size_t>(l.state.load(std::memory_order_relaxed))] += 1;
  }
  add_commands(core.reclaimed());
  e.family("als_commands_total", "counter", "Pitch commands sent, by the track state that made them.");
  for (std::size_t k = 0; k < kTrackStates; ++k) e.sample("als_commands_total", {{"state", state_label(k)}}, commands[k]);
  e.family("als_tracks", "gauge", "Live tracks by state.");
  for (std::size_t k = 0; k < kTrackStates; ++k) e.sample("als_tracks", {{"state", state_label(k)}}, tracks[k]);

  e.family("als_aircraft_samples_received_total", "counter", "Radar samples taken from DDS, per aircraft.");
  for (const auto& [id, l] : per)
    e.sample("als_aircraft_samples_received_total", {{"aircraft_id", id}}, static_cast<double>(l.received));
  e.family("als_aircraft_samples_used_total", "counter", "Radar samples fed to the filter, per aircraft.");
  for (const auto& [id, l] : per)
    e.sample("als_aircraft_samples_used_total", {{"aircraft_id", id}}, static_cast<double>(l.of(SampleFate::kUsed)));
  e.family("als_aircraft_samples_superseded_total", "counter", "Superseded radar samples, per aircraft.");
  for (const auto& [id, l] : per)
    e.sample("als_aircraft_samples_superseded_total", {{"aircraft_id", id}},
             static_cast<double>(l.of(SampleFate::kSuperseded)));
  e.family("als_aircraft_samples_rejected_total", "counter", "Refused radar samples, per aircraft and reason.");
  for (const auto& [id, l] : per)
    for (std::size_t k = 2; k < kSampleFates; ++k)
      e.sample("als_aircraft_samples_rejected_total", {{"aircraft_id", id}, {"reason", fate_label(k)}},
               static_cast<double>(l.by_fate[k]));
  e.family("als_aircraft_commands_total", "counter", "Pitch commands sent, per aircraft and track state.");
  for (const auto& [id, c] : per_commands)
    for (std::size_t k = 0; k < kTrackStates; ++k)
      e.sample("als_aircraft_commands_total", {{"aircraft_id", id}, {"state", state_label(k)}}, c[k]);

  // The lateral axis's core: the same accounting, its own families.
  if (const TrackerCore* lateral = tracker_.lateral_core()) {
    const auto lt = lateral->totals();
    e.counter("als_lateral_ticks_total", "Lateral ticks run (each makes one bank command).",
              static_cast<double>(lt.ticks));
    sample_families("als_lateral_samples_", "Lateral samples", lt.samples);
    std::array<double, kTrackStates> bank{}, lateral_tracks{};
    const auto count_bank = [&](const AircraftLedger& l) {
      for (std::size_t k = 0; k < kTrackStates; ++k)
        bank[k] += static_cast<double>(l.commands_by_state[k].load(std::memory_order_relaxed));
    };
    for (const auto& l : lateral->ledgers()) {
      if (!l.in_use.load(std::memory_order_acquire)) continue;
      count_bank(l);
      if (l.active.load(std::memory_order_relaxed))
        lateral_tracks[static_cast<std::size_t>(l.state.load(std::memory_order_relaxed))] += 1;
    }
    count_bank(lateral->reclaimed());
    e.family("als_lateral_commands_total", "counter", "Bank commands sent, by the lateral track state that made them.");
    for (std::size_t k = 0; k < kTrackStates; ++k)
      e.sample("als_lateral_commands_total", {{"state", state_label(k)}}, bank[k]);
    e.family("als_lateral_tracks", "gauge", "Live lateral tracks by state.");
    for (std::size_t k = 0; k < kTrackStates; ++k)
      e.sample("als_lateral_tracks", {{"state", state_label(k)}}, lateral_tracks[k]);
  }

  e.family("als_tick_compute_seconds", "histogram", "Compute time of one control tick (sample to command written).");
  e.histogram("als_tick_compute_seconds", {}, core.compute_buckets().snapshot());
  e.family("als_sample_age_seconds", "histogram",
           "Radar sample age at its tick: the writer's source timestamp to the tick start.");
  e.histogram("als_sample_age_seconds", {}, core.age_buckets().snapshot());
  e.family("als_loop_stage_seconds", "histogram",
           "The real-time loop's stages per wake with a radar sample: delivery (the radar's write to the loop awake), "
           "take, write (the command sends), tick (awake to the last command sent).");
  for (std::size_t k = 0; k < LoopStages::kStages; ++k) {
    const auto stage = static_cast<LoopStages::Stage>(k);
    e.histogram("als_loop_stage_seconds", {{"stage", std::string(LoopStages::kNames[k])}},
                tracker_.stages().buckets(stage).snapshot());
  }
  const auto spin = tracker_.spin_totals();
  e.counter("als_loop_spin_seconds_total", "Time the loop spent polling for a due sample (realtime.spin_s): its CPU cost.",
            static_cast<double>(spin.spun_ns) * 1e-9);
  e.counter("als_loop_spin_windows_total", "Spin windows the loop entered (realtime.spin_s).",
            static_cast<double>(spin.phases));
  e.counter("als_loop_spin_hits_total", "Spin windows a sample arrived in.", static_cast<double>(spin.hits));
  e.gauge("als_loop_heartbeat_age_seconds", "Time since the real-time loop's heartbeat last moved.", heartbeat_age_s());

  server_.write_metrics(e);
  return e.text();
}

}  // namespace als::tracker
