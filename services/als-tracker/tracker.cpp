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

als_wire_TrackState to_wire(TrackState s) noexcept {
  switch (s) {
    case TrackState::kAcquiring: return als_wire_TRACK_ACQUIRING;
    case TrackState::kTracking: return als_wire_TRACK_TRACKING;
    case TrackState::kCoasting: return als_wire_TRACK_COASTING;
    case TrackState::kLost: return als_wire_TRACK_LOST;
  }
  return als_wire_TRACK_LOST;
}

SampleLedger AircraftLedger::snapshot() const noexcept {
  SampleLedger l;
  l.received = received.load(std::memory_order_relaxed);
  for (std::size_t k = 0; k < kSampleFates; ++k) l.by_fate[k] = by_fate[k].load(std::memory_order_relaxed);
  return l;
}

Tracker::Tracker(const TrackerConfig& config, const dds::Participant& participant)
    : config_(config),
      dt_s_(config.loop.loop.ground.dt_s),
      period_ns_(seconds_to_ns(dt_s_)),
      deadline_ns_(seconds_to_ns(dt_s_ + config.timing.coast_margin_s)),
      expire_ns_(seconds_to_ns(config.track.expire_after_s)),
      topics_(participant, config.dds.radar_reliable),
      radar_reader_(participant, topics_.radar,
                    dds::with_requested_lease(dds::radar_qos(config.dds.radar_reliable), config.dds.peer_lease_s, dt_s_)),
      plan_reader_(participant, topics_.plan, dds::plan_qos()),
      command_writer_(participant, topics_.command,
                      dds::command_writer_qos(dt_s_, config.dds.offered_lease_s,
                                               static_cast<std::int32_t>(config.dds.ownership_strength))),
      status_writer_(participant, topics_.status, dds::status_qos()),
      stop_(participant),
      radar_ready_(radar_reader_),
      plan_ready_(plan_reader_),
      waitset_(participant),
      params_(config.track_params()) {
  waitset_.attach(stop_, kStopToken);
  waitset_.attach(radar_ready_, kRadarToken);
  waitset_.attach(plan_ready_, kPlanToken);
}

void Tracker::request_stop() noexcept {
  stopping_.store(true);
  stop_.trigger();
}

void Tracker::set_pending_params(const AircraftTrack::Params& params) {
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
      wake = std::min(wake, t.last_sample_ns + expire_ns_);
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
      if (AircraftLedger* l = ledger_for(w.aircraft_id)) {
        l->has_plan = true;
        l->retired = false;  // a new plan after retirement: the aircraft is back in the approach
      }
      if (Track* t = find(w.aircraft_id)) apply_plan(*t, *slot);
    }
    if (n < plans.size()) break;
  }
}

void Tracker::apply_plan(Track& t, const Plan& p) noexcept { t.track.set_plan(p.reference, p.epoch_seq); }

void Tracker::take_samples(std::int64_t now_ns) {
  for (;;) {
    dds_return_t rc = 0;
    const std::size_t n = radar_reader_.take(samples_, infos_, &rc);
    for (std::size_t i = 0; i < n; ++i) {
      // The radar retires an aircraft's track by disposing its instance:
      // with writedispose the sample carries data (the key, not a
      // measurement); with a plain dispose (as some vendors send it) it is a
      // key-only, invalid-data sample. Either way the key is filled in.
      //
      // The instance state is the instance's, not the sample's: samples
      // written before the dispose and taken in the same batch say DISPOSED
      // too. The dispose is the instance's last sample in the batch; the ones
      // before it are data, and are accounted for like any other.
      if (infos_[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED) {
        bool later = false;
        for (std::size_t j = i + 1; j < n && !later; ++j) later = samples_[j].aircraft_id == samples_[i].aircraft_id;
        if (!later) {
          retire(samples_[i].aircraft_id);
          continue;
        }
      }
      if (infos_[i].valid_data) handle_sample(samples_[i], infos_[i], now_ns);
    }
    if (n < samples_.size()) break;
  }
}

AircraftLedger* Tracker::find_ledger(std::uint32_t id) noexcept {
  for (auto& l : ledgers_)
    if (l.in_use.load(std::memory_order_relaxed) && l.aircraft_id.load(std::memory_order_relaxed) == id) return &l;
  return nullptr;
}

AircraftLedger* Tracker::ledger_for(std::uint32_t id) noexcept {
  if (AircraftLedger* l = find_ledger(id)) return l;
  AircraftLedger* free = nullptr;
  for (auto& l : ledgers_)
    if (!l.in_use.load(std::memory_order_relaxed)) {
      free = &l;
      break;
    }
  if (free == nullptr) return nullptr;
  free->aircraft_id.store(id, std::memory_order_relaxed);
  free->in_use.store(true, std::memory_order_release);
  return free;
}

void Tracker::handle_sample(const als_wire_RadarSample& s, const dds_sample_info_t& info, std::int64_t now_ns) {
  const std::int64_t start = runtime::monotonic_ns();
  // Age at arrival: from the writer's DDS source timestamp to now, both
  // CLOCK_REALTIME. On one host a true age (transport and queueing); across
  // hosts it includes their clock offset. (The round trip needs no clock
  // agreement: the sim measures it on its own clock.)
  const std::int64_t age = dds_time() - info.source_timestamp;
  age_ns_.push(static_cast<std::uint32_t>(std::clamp<std::int64_t>(age, 0, 0xFFFFFFFF)));
  const RadarMeasurement m{s.seq, s.altitude_m, s.range_m, static_cast<double>(age) * 1e-9};
  // A ledger is taken for an id only when its sample would start a track:
  // garbage under random ids cannot fill the table (it is counted as
  // unattributed).
  Track* track = find(s.aircraft_id);
  AircraftLedger* ledger = track != nullptr ? track->ledger : find_ledger(s.aircraft_id);
  // Checks in order (aircraft_track.hpp); nothing reaches a filter before
  // every one has passed.
  SampleFate fate = check_measurement(m, params_.validation);
  if (fate == SampleFate::kUsed && track == nullptr) {
    if (ledger == nullptr && config_.accept_unknown) ledger = ledger_for(s.aircraft_id);
    if (ledger != nullptr && ledger->retired) fate = SampleFate::kRetired;
    else if (!config_.accept_unknown && (ledger == nullptr || !ledger->has_plan)) fate = SampleFate::kUnknownAircraft;
    else if (ledger == nullptr || (track = create(s.aircraft_id, m, ledger, now_ns)) == nullptr) fate = SampleFate::kTableFull;
  }
  AircraftTrack::Output out;
  if (fate == SampleFate::kUsed) fate = track->track.on_sample(m, &out);
  (ledger != nullptr ? *ledger : unattributed_).count(fate);
  if (is_rejection(fate))
    emit({Event::Kind::kRejected, static_cast<std::uint8_t>(fate), s.aircraft_id, s.seq, s.altitude_m});
  if (fate != SampleFate::kUsed) return;
  track->last_measured_at_ns = s.measured_at_ns;
  track->last_sample_ns = start;
  track->next_deadline_ns = start + deadline_ns_;
  publish(*track, out, start);
}

void Tracker::retire(std::uint32_t id) noexcept {
  retired_.fetch_add(1, std::memory_order_relaxed);
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].active && tracks_[i].id == id) {
      emit({Event::Kind::kTrackRetired, 0, id, tracks_[i].track.status().last_used_seq, 0.0});
      drop(i, false);
    }
  if (AircraftLedger* l = find_ledger(id)) {
    l->retired = true;  // until a new plan for it arrives
    l->has_plan = false;
  }
}

Tracker::Track* Tracker::find(std::uint32_t id) noexcept {
  for (auto& t : tracks_)
    if (t.active && t.id == id) return &t;
  return nullptr;
}

Tracker::Track* Tracker::create(std::uint32_t id, const RadarMeasurement& first, AircraftLedger* ledger,
                                std::int64_t now_ns) noexcept {
  for (auto& t : tracks_) {
    if (t.active) continue;
    // params_ were validated at load or reload: no throw here.
    t.track = AircraftTrack(params_);
    t.track.start(first);
    t.id = id;
    t.active = true;
    t.ledger = ledger;
    t.last_state = TrackState::kAcquiring;
    t.command_seq = 0;
    t.last_sample_ns = now_ns;
    t.next_deadline_ns = now_ns + deadline_ns_;
    for (const auto& p : plans_)
      if (p.valid && p.id == id) apply_plan(t, p);
    ledger->state.store(als_wire_TRACK_ACQUIRING, std::memory_order_relaxed);
    ledger->state_since_ns.store(now_ns, std::memory_order_relaxed);
    ledger->active.store(true, std::memory_order_release);
    emit({Event::Kind::kTrackCreated, 0, id, first.seq, first.altitude_m});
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
  t.ledger->state.store(als_wire_TRACK_LOST, std::memory_order_relaxed);
  t.ledger->active.store(false, std::memory_order_release);
  if (silent) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kTrackDropped, 0, t.id, t.track.status().last_used_seq, 0.0});
  }
}

void Tracker::publish(Track& t, const AircraftTrack::Output& o, std::int64_t start_ns) noexcept {
  AircraftLedger& l = *t.ledger;
  als_wire_PitchCommand cmd{};
  cmd.aircraft_id = t.id;
  cmd.seq = ++t.command_seq;
  cmd.answers_seq = o.answers_seq;
  cmd.answers_measured_at_ns = t.last_measured_at_ns;
  cmd.pitch_cmd_rad = o.command.pitch_cmd_rad;
  cmd.state = to_wire(o.state);
  cmd.reference_m = o.reference_m;
  cmd.position_m = o.command.position_m;
  cmd.error_m = o.command.error_m;
  cmd.ze_m = o.command.ze_m;
  cmd.error_rate_m_s = o.command.ze_rate_m_s;
  cmd.error_acc_m_s2 = o.command.ze_acc_m_s2;
  if (command_writer_.write(cmd) < 0) {
    write_failures_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kWriteFailed, 0, t.id, cmd.seq, 0.0});
  } else {
    l.commands.fetch_add(1, std::memory_order_relaxed);
  }
  const auto& st = t.track.status();
  if (o.state != t.last_state) {
    const std::int64_t since = l.state_since_ns.load(std::memory_order_relaxed);
    emit({Event::Kind::kStateChanged, static_cast<std::uint8_t>(o.state), t.id, o.slot,
          static_cast<double>(start_ns - since) * 1e-9});
    l.state_since_ns.store(start_ns, std::memory_order_relaxed);
    t.last_state = o.state;
  }
  l.state.store(cmd.state, std::memory_order_relaxed);
  l.transitions.store(st.transitions, std::memory_order_relaxed);
  l.reacquisitions.store(st.reacquisitions, std::memory_order_relaxed);
  l.last_seq.store(st.last_used_seq, std::memory_order_relaxed);
  l.last_cmd_rad.store(cmd.pitch_cmd_rad, std::memory_order_relaxed);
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
    // Several deadlines may have passed (a stalled process): one tick each,
    // so the filters' time stays the radar's.
    while (config_.timing.coast_enabled && now_ns >= t.next_deadline_ns && !t.track.expired()) {
      const std::int64_t start = runtime::monotonic_ns();
      const auto o = t.track.coast();
      if (o.state == TrackState::kLost) {
        lost_ticks_.fetch_add(1, std::memory_order_relaxed);
        t.ledger->lost_ticks.fetch_add(1, std::memory_order_relaxed);
      } else {
        deadline_misses_.fetch_add(1, std::memory_order_relaxed);
        t.ledger->coasted.fetch_add(1, std::memory_order_relaxed);
      }
      t.next_deadline_ns += period_ns_;
      publish(t, o, start);
    }
    if (t.track.expired() || now_ns - t.last_sample_ns >= expire_ns_) drop(i, true);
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
  // Live tracks first, then the aircraft accounted for without one, up to
  // the sequence's bound.
  std::vector<als_wire_AircraftStatus> aircraft;
  const std::int64_t now = runtime::monotonic_ns();
  for (bool live : {true, false})
    for (const auto& l : ledgers_) {
      if (!l.in_use.load(std::memory_order_acquire) || l.active.load(std::memory_order_acquire) != live) continue;
      if (aircraft.size() == kMaxAircraft) break;
      const auto ledger = l.snapshot();
      als_wire_AircraftStatus a{};
      a.aircraft_id = l.aircraft_id.load(std::memory_order_relaxed);
      a.state = static_cast<als_wire_TrackState>(l.state.load(std::memory_order_relaxed));
      a.time_in_state_s = static_cast<double>(now - l.state_since_ns.load(std::memory_order_relaxed)) * 1e-9;
      a.transitions = l.transitions.load(std::memory_order_relaxed);
      a.reacquisitions = l.reacquisitions.load(std::memory_order_relaxed);
      a.samples_received = ledger.received;
      a.samples_used = ledger.of(SampleFate::kUsed);
      a.samples_superseded = ledger.of(SampleFate::kSuperseded);
      a.samples_rejected = ledger.rejected();
      for (std::size_t k = 0; k < kSampleFates; ++k) a.samples_by_fate[k] = ledger.by_fate[k];
      a.commands_sent = l.commands.load(std::memory_order_relaxed);
      a.coasted_ticks = l.coasted.load(std::memory_order_relaxed);
      a.lost_ticks = l.lost_ticks.load(std::memory_order_relaxed);
      a.last_seq = l.last_seq.load(std::memory_order_relaxed);
      a.last_pitch_cmd_rad = l.last_cmd_rad.load(std::memory_order_relaxed);
      aircraft.push_back(a);
    }
  const auto t = totals();
  als_wire_TrackerStatus s{};
  s.tracker_id = static_cast<std::uint32_t>(config_.daemon.id);
  s.stamp_ns = runtime::monotonic_ns();
  s.ticks = t.ticks;
  s.overruns = t.overruns;
  s.deadline_misses = t.deadline_misses;
  s.samples_received = t.samples.received;
  s.samples_used = t.samples.of(SampleFate::kUsed);
  s.samples_superseded = t.samples.of(SampleFate::kSuperseded);
  s.samples_rejected = t.samples.rejected();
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
  for (const auto& l : ledgers_) n += l.active.load(std::memory_order_relaxed) ? 1U : 0U;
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
  t.lost_ticks = lost_ticks_.load();
  t.events_lost = events_lost_.load();
  auto add = [&](const AircraftLedger& l) {
    const auto x = l.snapshot();
    t.samples.received += x.received;
    for (std::size_t k = 0; k < kSampleFates; ++k) t.samples.by_fate[k] += x.by_fate[k];
  };
  for (const auto& l : ledgers_)
    if (l.in_use.load(std::memory_order_acquire)) add(l);
  add(unattributed_);
  return t;
}

std::uint32_t Tracker::radar_deadline_misses() {
  if (config_.dds.peer_lease_s <= 0.0) return 0;
  dds_requested_deadline_missed_status_t st{};
  if (dds_get_requested_deadline_missed_status(radar_reader_.get(), &st) != DDS_RETCODE_OK) return 0;
  return st.total_count;
}

std::optional<std::pair<std::uint32_t, std::uint32_t>> Tracker::poll_peer_status() {
  if (config_.dds.peer_lease_s <= 0.0) return std::nullopt;
  dds_liveliness_changed_status_t live{};
  if (dds_get_liveliness_changed_status(radar_reader_.get(), &live) != DDS_RETCODE_OK ||
      live.alive_count == radar_writers_alive_)
    return std::nullopt;
  const std::pair<std::uint32_t, std::uint32_t> change{live.alive_count, radar_writers_alive_};
  radar_writers_alive_ = live.alive_count;
  return change;
}

}  // namespace als::tracker
