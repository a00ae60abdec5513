#include "tracker.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "runtime.hpp"

namespace als::tracker {
namespace {

constexpr dds_attach_t kStopToken = 1;
constexpr dds_attach_t kRadarToken = 2;
constexpr dds_attach_t kPlanToken = 3;
// With no track to coast, the loop still wakes this often to pick up
// parameter hand-offs [ns].
constexpr std::int64_t kIdleWakeNs = 100'000'000;

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

const char* to_string(Rejection r) noexcept {
  switch (r) {
    case Rejection::kNonFinite: return "non-finite";
    case Rejection::kOutOfRange: return "out-of-range";
    case Rejection::kOldSequence: return "old-sequence";
    case Rejection::kTableFull: return "table-full";
  }
  return "?";
}

Tracker::Tracker(const TrackerConfig& config, const dds::Participant& participant)
    : config_(config),
      dt_s_(config.loop.loop.ground.dt_s),
      period_ns_(seconds_to_ns(dt_s_)),
      deadline_ns_(seconds_to_ns(dt_s_ + config.timing.coast_margin_s)),
      drop_ns_(seconds_to_ns(config.timing.drop_after_s)),
      topics_(participant, config.dds.radar_reliable),
      radar_reader_(participant, topics_.radar, dds::radar_qos(config.dds.radar_reliable)),
      plan_reader_(participant, topics_.plan, dds::plan_qos()),
      command_writer_(participant, topics_.command, dds::command_qos()),
      status_writer_(participant, topics_.status, dds::status_qos()),
      stop_(participant),
      radar_ready_(radar_reader_),
      plan_ready_(plan_reader_),
      waitset_(participant),
      params_(config.loop.loop.ground) {
  waitset_.attach(stop_, kStopToken);
  waitset_.attach(radar_ready_, kRadarToken);
  waitset_.attach(plan_ready_, kPlanToken);
}

void Tracker::request_stop() noexcept {
  stopping_.store(true);
  stop_.trigger();
}

void Tracker::set_pending_params(const GroundController::Params& params) {
  while (pending_busy_.test_and_set(std::memory_order_acquire)) {
  }
  pending_ = params;
  pending_busy_.clear(std::memory_order_release);
  pending_ready_.store(true, std::memory_order_release);
}

void Tracker::run() {
  std::array<dds_attach_t, 4> triggered{};
  while (!stopping_.load(std::memory_order_relaxed)) {
    // Pick up new parameters without waiting: skip if the writer holds the box.
    if (pending_ready_.load(std::memory_order_acquire) && !pending_busy_.test_and_set(std::memory_order_acquire)) {
      params_ = pending_;
      pending_ready_.store(false, std::memory_order_relaxed);
      pending_busy_.clear(std::memory_order_release);
    }
    heartbeat_.fetch_add(1, std::memory_order_relaxed);
    std::int64_t now = runtime::monotonic_ns();
    std::int64_t wake = now + kIdleWakeNs;
    for (const auto& t : tracks_) {
      if (!t.active) continue;
      if (config_.timing.coast_enabled) wake = std::min(wake, t.next_deadline_ns);
      wake = std::min(wake, t.last_sample_ns + drop_ns_);
    }
    waitset_.wait(wake - now, triggered);
    if (stop_.triggered()) break;
    now = runtime::monotonic_ns();
    take_plans();  // before samples: a plan acknowledged before sample 0 applies to it
    take_samples(now);
    coast_due_tracks(runtime::monotonic_ns());
  }
}

void Tracker::take_plans() {
  std::array<als_wire_ApproachPlan, 8> plans{};
  std::array<dds_sample_info_t, 8> infos{};
  for (;;) {
    const std::size_t n = plan_reader_.take(plans, infos);
    for (std::size_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& w = plans[i];
      Plan* slot = nullptr;
      for (auto& p : plans_)
        if (p.valid && p.id == w.aircraft_id) slot = &p;
      if (!slot)
        for (auto& p : plans_)
          if (!p.valid) { slot = &p; break; }
      if (!slot) continue;  // more plans than aircraft slots
      Reference r = runtime::from_wire(w);
      bool ok = true;
      try {
        r.validate();
      } catch (...) {  // a plan is not real-time data; validate() is allowed to throw here
        ok = false;
      }
      if (!ok) continue;
      *slot = Plan{w.aircraft_id, true, r, w.epoch_seq, w.revision};
      emit({Event::Kind::kPlan, 0, w.aircraft_id, w.revision, r.start_m});
      if (Track* t = find(w.aircraft_id)) apply_plan(*t, *slot);
    }
    if (n < plans.size()) break;
  }
}

void Tracker::apply_plan(Track& t, const Plan& p) noexcept {
  t.plan = p.reference;
  t.epoch_seq = p.epoch_seq;
  t.has_plan = true;
}

void Tracker::take_samples(std::int64_t now_ns) {
  for (;;) {
    dds_return_t rc = 0;
    const std::size_t n = radar_reader_.take(samples_, infos_, &rc);
    for (std::size_t i = 0; i < n; ++i) {
      // The radar retires an aircraft's track by disposing its instance:
      // with writedispose the sample carries data (the key, not a
      // measurement); with a plain dispose (as some vendors send it) it is a
      // key-only, invalid-data sample. Either way the key is filled in.
      if (infos_[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED) {
        retire(samples_[i].aircraft_id);
        continue;
      }
      if (infos_[i].valid_data) handle_sample(samples_[i], infos_[i], now_ns);
    }
    if (n < samples_.size()) break;
  }
}

std::optional<Rejection> Tracker::validate(const als_wire_RadarSample& s, const Track* track) const noexcept {
  if (!std::isfinite(s.altitude_m) || !std::isfinite(s.range_m)) return Rejection::kNonFinite;
  const auto& v = config_.validation;
  if (s.altitude_m < v.min_altitude_m || s.altitude_m > v.max_altitude_m || s.range_m < 0.0 || s.range_m > v.max_range_m)
    return Rejection::kOutOfRange;
  if (track && s.seq <= track->last_seq) return Rejection::kOldSequence;
  return std::nullopt;
}

void Tracker::handle_sample(const als_wire_RadarSample& s, const dds_sample_info_t& info, std::int64_t now_ns) {
  const std::int64_t start = runtime::monotonic_ns();
  // Age at tick start: from the writer's DDS source timestamp to now, both
  // CLOCK_REALTIME. On one host a true age (transport and queueing); across
  // hosts it includes their clock offset. (The round trip needs no clock
  // agreement: the sim measures it on its own clock.)
  const std::int64_t age = dds_time() - info.source_timestamp;
  age_ns_.push(static_cast<std::uint32_t>(std::clamp<std::int64_t>(age, 0, 0xFFFFFFFF)));
  Track* track = find(s.aircraft_id);
  // The counters of a track that does not exist yet are counted once it does;
  // a sample rejected before its track exists is counted against no aircraft.
  auto reject = [&](Rejection why, std::size_t index) {
    total_received_.fetch_add(1, std::memory_order_relaxed);
    total_rejected_by_[static_cast<std::size_t>(why)].fetch_add(1, std::memory_order_relaxed);
    if (index < kMaxAircraft) {
      auto& c = counters_[index];
      c.received.fetch_add(1, std::memory_order_relaxed);
      c.rejected.fetch_add(1, std::memory_order_relaxed);
      c.rejected_by[static_cast<std::size_t>(why)].fetch_add(1, std::memory_order_relaxed);
    }
    emit({Event::Kind::kRejected, static_cast<std::uint8_t>(why), s.aircraft_id, s.seq, s.altitude_m});
  };
  if (auto why = validate(s, track)) {
    reject(*why, track ? static_cast<std::size_t>(track - tracks_.data()) : kMaxAircraft);
    return;
  }
  if (!track) track = create(s.aircraft_id, s.altitude_m, now_ns);
  if (!track) {
    reject(Rejection::kTableFull, kMaxAircraft);
    return;
  }
  const auto index = static_cast<std::size_t>(track - tracks_.data());
  counters_[index].received.fetch_add(1, std::memory_order_relaxed);
  total_received_.fetch_add(1, std::memory_order_relaxed);
  tick(index, false, &s, start);
}

void Tracker::retire(std::uint32_t id) noexcept {
  retired_.fetch_add(1, std::memory_order_relaxed);
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].active && tracks_[i].id == id) {
      emit({Event::Kind::kTrackRetired, 0, id, tracks_[i].last_seq, 0.0});
      drop(i, false);
    }
}

Tracker::Track* Tracker::find(std::uint32_t id) noexcept {
  for (auto& t : tracks_)
    if (t.active && t.id == id) return &t;
  return nullptr;
}

Tracker::Track* Tracker::create(std::uint32_t id, double altitude_m, std::int64_t now_ns) noexcept {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (t.active) continue;
    // Construction validated params_ already (at load or reload): no throw here.
    t.controller = GroundController(params_);
    t.controller.reset(altitude_m);
    t.id = id;
    t.active = true;
    t.has_plan = false;
    t.plan = Reference{};
    t.plan.kind = Reference::Kind::kHold;
    t.plan.start_m = altitude_m;  // until a plan arrives: hold the altitude of acquisition
    t.epoch_seq = 0;
    t.last_seq = 0;
    t.coasts_since_sample = 0;
    t.command_seq = 0;
    t.last_sample_ns = now_ns;
    t.next_deadline_ns = now_ns + deadline_ns_;
    for (const auto& p : plans_)
      if (p.valid && p.id == id) apply_plan(t, p);
    auto& c = counters_[i];
    c.aircraft_id.store(id, std::memory_order_relaxed);
    c.state.store(als_wire_TRACK_ACQUIRING, std::memory_order_relaxed);
    for (auto* a : {&c.received, &c.used, &c.rejected, &c.commands, &c.coasted, &c.last_seq})
      a->store(0, std::memory_order_relaxed);
    for (auto& r : c.rejected_by) r.store(0, std::memory_order_relaxed);
    c.active.store(true, std::memory_order_release);
    emit({Event::Kind::kTrackCreated, 0, id, 0, altitude_m});
    return &t;
  }
  return nullptr;
}

void Tracker::drop(std::size_t index, bool silent) noexcept {
  Track& t = tracks_[index];
  als_wire_PitchCommand last{};
  last.aircraft_id = t.id;
  last.seq = ++t.command_seq;
  last.state = als_wire_TRACK_LOST;
  if (command_writer_.writedispose(last) < 0) write_failures_.fetch_add(1, std::memory_order_relaxed);
  t.active = false;
  counters_[index].state.store(als_wire_TRACK_LOST, std::memory_order_relaxed);
  counters_[index].active.store(false, std::memory_order_release);
  if (silent) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kTrackDropped, 0, t.id, t.last_seq, 0.0});
  }
}

double Tracker::reference_at(const Track& t, std::uint64_t seq) const noexcept {
  // Plan time is the radar's sample clock (als.idl, ApproachPlan).
  const double plan_t = static_cast<double>(static_cast<std::int64_t>(seq) - t.epoch_seq) * dt_s_;
  return t.plan.at(plan_t);
}

void Tracker::tick(std::size_t index, bool coasting, const als_wire_RadarSample* sample, std::int64_t start_ns) noexcept {
  Track& t = tracks_[index];
  auto& c = counters_[index];
  als_wire_PitchCommand cmd{};
  GroundController::Command out;
  if (coasting) {
    ++t.coasts_since_sample;
    const std::uint64_t expected_seq = t.last_seq + t.coasts_since_sample;
    cmd.reference_m = reference_at(t, expected_seq);
    out = t.controller.coast(cmd.reference_m);
    cmd.state = als_wire_TRACK_COASTING;
    c.coasted.fetch_add(1, std::memory_order_relaxed);
    deadline_misses_.fetch_add(1, std::memory_order_relaxed);
    t.next_deadline_ns += period_ns_;
    emit({Event::Kind::kCoasted, 0, t.id, expected_seq, 0.0});
  } else {
    const bool first = c.used.load(std::memory_order_relaxed) == 0;
    t.last_seq = sample->seq;
    t.coasts_since_sample = 0;
    t.last_measured_at_ns = sample->measured_at_ns;
    t.last_sample_ns = start_ns;
    t.next_deadline_ns = start_ns + deadline_ns_;
    cmd.reference_m = reference_at(t, sample->seq);
    out = t.controller.step(sample->altitude_m, cmd.reference_m);
    cmd.state = first ? als_wire_TRACK_ACQUIRING : als_wire_TRACK_TRACKING;
    c.used.fetch_add(1, std::memory_order_relaxed);
    total_used_.fetch_add(1, std::memory_order_relaxed);
    c.last_seq.store(sample->seq, std::memory_order_relaxed);
  }
  cmd.aircraft_id = t.id;
  cmd.seq = ++t.command_seq;
  cmd.answers_seq = t.last_seq;
  cmd.answers_measured_at_ns = t.last_measured_at_ns;
  cmd.pitch_cmd_rad = out.pitch_cmd_rad;
  cmd.position_m = out.position_m;
  cmd.error_m = out.error_m;
  cmd.ze_m = out.ze_m;
  cmd.error_rate_m_s = out.ze_rate_m_s;
  cmd.error_acc_m_s2 = out.ze_acc_m_s2;
  if (command_writer_.write(cmd) < 0) {
    write_failures_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kWriteFailed, 0, t.id, cmd.seq, 0.0});
  } else {
    c.commands.fetch_add(1, std::memory_order_relaxed);
  }
  c.state.store(cmd.state, std::memory_order_relaxed);
  c.last_cmd_rad.store(cmd.pitch_cmd_rad, std::memory_order_relaxed);
  ticks_.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t compute = runtime::monotonic_ns() - start_ns;
  if (compute > period_ns_) {
    overruns_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kOverrun, 0, t.id, cmd.seq, static_cast<double>(compute)});
  }
  compute_ns_.push(static_cast<std::uint32_t>(std::min<std::int64_t>(compute, 0xFFFFFFFF)));
}

void Tracker::coast_due_tracks(std::int64_t now_ns) {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (!t.active) continue;
    if (now_ns - t.last_sample_ns >= drop_ns_) {
      drop(i, true);
      continue;
    }
    // Several deadlines may have passed (a stalled process): one coasting
    // tick each, so the filter's time stays the radar's.
    while (config_.timing.coast_enabled && t.active && now_ns >= t.next_deadline_ns)
      tick(i, true, nullptr, runtime::monotonic_ns());
  }
}

void Tracker::emit(Event e) noexcept {
  if (!events_.push(e)) events_lost_.fetch_add(1, std::memory_order_relaxed);
}

void Tracker::drain_events(const std::function<void(const Event&)>& sink) {
  events_.consume_all(sink);
}

als_wire_TrackerStatus Tracker::publish_status() {
  std::vector<std::int64_t> compute, age;
  compute_ns_.consume_all([&](std::uint32_t v) {
    compute.push_back(v);
    compute_hist_.record(v);
  });
  age_ns_.consume_all([&](std::uint32_t v) {
    age.push_back(v);
    age_hist_.record(v);
  });
  const auto p = runtime::percentiles(std::move(compute));
  const auto pa = runtime::percentiles(std::move(age));
  std::vector<als_wire_AircraftStatus> aircraft;
  for (const auto& c : counters_) {
    if (!c.active.load(std::memory_order_acquire)) continue;
    als_wire_AircraftStatus a{};
    a.aircraft_id = c.aircraft_id.load(std::memory_order_relaxed);
    a.state = static_cast<als_wire_TrackState>(c.state.load(std::memory_order_relaxed));
    a.samples_received = c.received.load(std::memory_order_relaxed);
    a.samples_used = c.used.load(std::memory_order_relaxed);
    a.samples_rejected = c.rejected.load(std::memory_order_relaxed);
    a.commands_sent = c.commands.load(std::memory_order_relaxed);
    a.coasted_ticks = c.coasted.load(std::memory_order_relaxed);
    a.last_seq = c.last_seq.load(std::memory_order_relaxed);
    a.last_pitch_cmd_rad = c.last_cmd_rad.load(std::memory_order_relaxed);
    aircraft.push_back(a);
  }
  const auto t = totals();
  als_wire_TrackerStatus s{};
  s.tracker_id = static_cast<std::uint32_t>(config_.daemon.id);
  s.stamp_ns = runtime::monotonic_ns();
  s.ticks = t.ticks;
  s.overruns = t.overruns;
  s.deadline_misses = t.deadline_misses;
  s.samples_rejected = t.rejected;
  s.aircraft_dropped = t.dropped;
  s.tick_compute_p50_ns = static_cast<std::uint32_t>(p.p50_ns);
  s.tick_compute_p99_ns = static_cast<std::uint32_t>(p.p99_ns);
  s.tick_compute_max_ns = static_cast<std::uint32_t>(p.max_ns);
  s.sample_age_p50_ns = static_cast<std::uint32_t>(pa.p50_ns);
  s.sample_age_p99_ns = static_cast<std::uint32_t>(pa.p99_ns);
  s.sample_age_max_ns = static_cast<std::uint32_t>(pa.max_ns);
  s.aircraft._buffer = aircraft.data();
  s.aircraft._length = static_cast<std::uint32_t>(aircraft.size());
  s.aircraft._maximum = s.aircraft._length;
  s.aircraft._release = false;
  status_writer_.write(s);
  s.aircraft._buffer = nullptr;  // the vector owned it; the returned copy carries no sequence
  s.aircraft._length = s.aircraft._maximum = 0;
  return s;
}

std::size_t Tracker::active_tracks() const noexcept {
  std::size_t n = 0;
  for (const auto& c : counters_) n += c.active.load(std::memory_order_relaxed) ? 1U : 0U;
  return n;
}

Tracker::Totals Tracker::totals() const {
  Totals t{};
  t.ticks = ticks_.load();
  t.overruns = overruns_.load();
  t.deadline_misses = deadline_misses_.load();
  t.dropped = dropped_.load();
  t.retired = retired_.load();
  t.write_failures = write_failures_.load();
  t.received = total_received_.load();
  t.used = total_used_.load();
  for (std::size_t k = 0; k < kRejectionKinds; ++k) {
    t.rejected_by[k] = total_rejected_by_[k].load();
    t.rejected += t.rejected_by[k];
  }
  return t;
}

}  // namespace als::tracker
