#include "als/tracker/core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>

#include "als/runtime/clock.hpp"

namespace als::tracker {

PlanInput lateral_plan_of(const PlanInput& p) noexcept {
  PlanInput l;
  l.aircraft_id = p.aircraft_id;
  l.revision = p.revision;
  l.epoch_seq = p.epoch_seq;
  l.lockstep = p.lockstep;
  l.reference = Reference{};  // a hold at 0 m: the course
  return l;
}

std::int64_t MonotonicClock::now_ns() const noexcept { return runtime::monotonic_ns(); }

SampleLedger AircraftLedger::snapshot() const noexcept {
  SampleLedger l;
  l.received = received.load(std::memory_order_relaxed);
  for (std::size_t k = 0; k < kSampleFates; ++k) l.by_fate[k] = by_fate[k].load(std::memory_order_relaxed);
  return l;
}

TrackerCore::TrackerCore(const CoreSettings& config, CommandSink& sink, const Clock& clock, SendTiming sends)
    : config_(config),
      sink_(sink),
      clock_(clock),
      send_timing_(sends),
      period_ns_(to_ns(config.dt_s())),
      deadline_ns_(to_ns(config.dt_s() + config.coast_margin_s)),
      expire_ns_(to_ns(config.track.expire_after_s)),
      late_slots_(static_cast<std::uint64_t>(std::ceil(config.track.validation.max_age_s / config.dt_s()))),
      lost_slots_(static_cast<std::uint64_t>(std::ceil(config.track.lost_after_s / config.dt_s()))),
      tracks_(config.max_aircraft),
      plans_(config.max_aircraft),
      max_ledgers_(config.max_ledgers),
      ledgers_(std::make_unique<AircraftLedger[]>(config.max_ledgers)),
      ledger_index_(config.max_ledgers),
      deadlines_(config.max_aircraft),
      prototype_(config.track),
      approach_prototype_(config.approach),
      geometry_digest_(geometry_digest(config.approach.geometry)),
      events_(std::max<std::size_t>(4096, 8 * config.max_aircraft)),
      compute_ns_(std::max<std::size_t>(4096, 64 * config.max_aircraft)),
      age_ns_(std::max<std::size_t>(4096, 64 * config.max_aircraft)),
      send_ns_(std::max<std::size_t>(4096, 64 * config.max_aircraft)) {
  // Free stacks popped from the back: the lowest slot first.
  const auto fill = [](std::vector<std::uint32_t>& v, std::size_t n) {
    v.reserve(n);
    for (std::size_t i = n; i-- > 0;) v.push_back(static_cast<std::uint32_t>(i));
  };
  fill(free_tracks_, tracks_.size());
  fill(free_plans_, plans_.size());
  fill(free_ledgers_, max_ledgers_);
  // Room for a take's commands: each live track's, and a coast and a final each.
  if (send_timing_ == SendTiming::kDeferred) outbox_.reserve(std::max<std::size_t>(64, 2 * tracks_.size()));
}

void TrackerCore::set_pending_params(const AircraftTrack::Params& params) {
  const AircraftTrack fresh(params);  // validates, off the real-time path
  while (pending_busy_.test_and_set(std::memory_order_acquire)) {
  }
  pending_ = fresh;
  pending_busy_.clear(std::memory_order_release);
  pending_ready_.store(true, std::memory_order_release);
}

void TrackerCore::adopt_pending_params() noexcept {
  // Without waiting: skip if the writer holds the box.
  if (pending_ready_.load(std::memory_order_acquire) && !pending_busy_.test_and_set(std::memory_order_acquire)) {
    prototype_ = pending_;
    pending_ready_.store(false, std::memory_order_relaxed);
    pending_busy_.clear(std::memory_order_release);
  }
}

std::int64_t TrackerCore::next_wake_ns(std::int64_t now_ns, std::int64_t idle_ns) const noexcept {
  const std::int64_t idle = now_ns + idle_ns;
  return deadlines_.empty() ? idle : std::min(idle, deadlines_.top_ns());
}

void TrackerCore::schedule(Track& t) noexcept {
  const auto slot = static_cast<std::uint32_t>(&t - tracks_.data());
  if (!t.active || t.lockstep) {
    deadlines_.remove(slot);
    return;
  }
  const std::int64_t expiry = t.last_sample_ns + expire_ns_;
  deadlines_.set(slot, config_.coast_enabled ? std::min(t.next_deadline_ns, expiry) : expiry);
}

void TrackerCore::release_plan(AircraftLedger& l) noexcept {
  if (l.plan_slot == kNoSlot) return;
  plans_[l.plan_slot].valid = false;
  plans_[l.plan_slot].ledger = nullptr;
  free_plans_.push_back(l.plan_slot);
  l.plan_slot = kNoSlot;
  l.plan_revision.store(0, std::memory_order_relaxed);
}

void TrackerCore::reject_plan(const PlanInput& p, const char* why) noexcept {
  plans_rejected_.fetch_add(1, std::memory_order_relaxed);
  Event e{Event::Kind::kPlanRejected, 0, p.aircraft_id, p.revision, 0.0, {}};
  std::snprintf(e.text.data(), e.text.size(), "%s", why);
  emit(e);
}

void TrackerCore::on_plan(const PlanInput& w) noexcept {
  // A plan is not real-time data: validate() may throw here, and the reason
  // goes to the log.
  try {
    w.reference.validate();
  } catch (const std::exception& ex) {
    reject_plan(w, ex.what());
    return;
  }
  if (w.approach && !(std::abs(w.deck_phase_rad) <= 1e3)) {
    reject_plan(w, "deck_phase_rad is not a finite phase within ±1000 rad");
    return;
  }
  // An approach flown on another geometry than the one it was planned for
  // puts the aircraft short of the runway or the ramp: refused, both named.
  if (const auto& own = config_.approach.geometry;
      w.approach && w.geometry_digest != 0 && w.geometry_digest != geometry_digest_) {
    char plan[48], mine[48], why[sizeof(Event::text)];
    describe(w.geometry, plan, sizeof plan);
    describe(own, mine, sizeof mine);
    std::snprintf(why, sizeof why, "made for %s; this tracker flies %s%s", plan, mine,
                  std::strcmp(plan, mine) == 0 ? " (other [approach] settings differ)" : "");
    reject_plan(w, why);
    return;
  }
  const std::int64_t now = clock_.now_ns();
  const AircraftLedger* known = find_ledger(w.aircraft_id);
  if (const Plan* stored = known != nullptr ? plan_of(*known) : nullptr;
      stored != nullptr && w.revision < stored->input.revision) {
    char why[96];
    std::snprintf(why, sizeof why, "its revision is below the stored revision %llu",
                  static_cast<unsigned long long>(stored->input.revision));
    reject_plan(w, why);
    return;
  }
  AircraftLedger* l = ledger_for(w.aircraft_id, now);
  if (l == nullptr) {
    reject_plan(w, "the aircraft table (tables.max_ledgers) is full, no entry silent long enough to reclaim");
    return;
  }
  Plan* slot = plan_slot_for(*l, now);
  if (slot == nullptr) {
    reject_plan(w, "the plan table (tables.max_aircraft) is full, every plan of a tracked aircraft");
    return;
  }
  *slot = Plan{true, w, now, l};
  l->plan_slot = static_cast<std::uint32_t>(slot - plans_.data());
  plans_accepted_.fetch_add(1, std::memory_order_relaxed);
  emit({Event::Kind::kPlan, 0, w.aircraft_id, w.revision, w.reference.start_m, {}});
  l->plan_revision.store(w.revision, std::memory_order_relaxed);
  l->retired = false;  // a new plan after retirement: the aircraft is back in the approach
  l->last_active_ns = now;
  if (Track* t = track_of(*l)) {
    apply_plan(*t, w);
    schedule(*t);
  }
}

void TrackerCore::apply_plan(Track& t, const PlanInput& p) noexcept {
  t.track.set_plan(p.reference, p.epoch_seq);
  t.lockstep = p.lockstep;
  t.approach = p.approach;
  if (p.approach) {
    t.approach_reference.start(approach_prototype_, config_.approach.geometry.deck_heave_phase_rad + p.deck_phase_rad,
                               p.epoch_seq);
    t.track.set_reference_source(&t.approach_reference);
    t.report = ApproachObservation{};
    t.ledger->approach_phase.store(static_cast<int>(ApproachPhase::kAcquired), std::memory_order_relaxed);
    t.ledger->waveoff_reason.store(0, std::memory_order_relaxed);
  } else {
    t.track.set_reference_source(nullptr);
    t.ledger->approach_phase.store(-1, std::memory_order_relaxed);
  }
}

void TrackerCore::on_report(const ReportInput& r) noexcept {
  Track* t = find(r.aircraft_id);
  if (t == nullptr || !t->approach) return;
  t->report.coupled = r.coupled;
  t->report.flying_commands = r.flying_commands;
  t->report.on_ground = r.on_ground;
  if (r.on_ground) {
    ApproachObservation o;
    o.on_ground = true;
    note_phase(*t, t->approach_reference.guidance().monitor(o));
  }
}

void TrackerCore::note_phase(Track& t, bool changed) noexcept {
  const auto& g = t.approach_reference.guidance();
  AircraftLedger& l = *t.ledger;
  l.time_to_go_s.store(g.state().last.time_to_go_s, std::memory_order_relaxed);
  l.uncouples.store(g.state().uncouples, std::memory_order_relaxed);
  if (!changed) return;
  l.approach_transitions.fetch_add(1, std::memory_order_relaxed);
  l.approach_phase.store(static_cast<int>(g.phase()), std::memory_order_relaxed);
  l.waveoff_reason.store(static_cast<int>(g.state().waveoff_reason), std::memory_order_relaxed);
  if (g.phase() == ApproachPhase::kWaveOff) l.waveoffs.fetch_add(1, std::memory_order_relaxed);
  Event e{Event::Kind::kApproachPhase, static_cast<std::uint8_t>(g.phase()), t.id, t.track.status().slot,
          g.state().last.time_to_go_s, {}};
  e.text[0] = static_cast<char>(g.state().waveoff_reason);
  emit(e);
}

void TrackerCore::on_lateral(std::uint32_t aircraft_id, std::uint64_t slot, double error_m) noexcept {
  if (AircraftLedger* l = find_ledger(aircraft_id)) l->lateral[slot & 1U] = {slot, error_m, true};
}

void TrackerCore::monitor_approach(Track& t, const AircraftTrack::Output& o, Command& cmd) noexcept {
  auto& g = t.approach_reference.guidance();
  bool changed = false;
  if (o.state == TrackState::kLost && prototype_.params().lost_policy == AircraftTrack::LostPolicy::kWaveOff && !g.finished()) {
    g.wave_off(WaveOffReason::kTrackLost, o.command.position_m);
    changed = true;
  } else {
    ApproachObservation obs = t.report;
    obs.on_ground = false;  // a touchdown is taken when it is reported
    obs.tracking = o.state == TrackState::kTracking || o.state == TrackState::kCoasting;
    obs.error_m = o.command.error_m;
    obs.position_m = o.command.position_m;
    obs.error_rate_m_s = o.command.ze_rate_m_s;
    if (o.slot > 0) {
      const auto& seen = t.ledger->lateral[(o.slot - 1) & 1U];
      if (seen.valid && seen.slot == o.slot - 1) {
        obs.lateral_known = true;
        obs.lateral_error_m = seen.error_m;
      }
    }
    changed = g.monitor(obs);
  }
  note_phase(t, changed);
  cmd.approach = true;
  cmd.phase = g.phase();
  cmd.waveoff_reason = g.state().waveoff_reason;
  cmd.time_to_go_s = g.state().last.time_to_go_s;
}

TrackerCore::Plan* TrackerCore::plan_slot_for(AircraftLedger& l, std::int64_t now_ns) noexcept {
  if (l.plan_slot != kNoSlot) return &plans_[l.plan_slot];
  if (!free_plans_.empty()) {
    Plan* p = &plans_[free_plans_.back()];
    free_plans_.pop_back();
    return p;
  }
  // The table is full: the oldest plan of an aircraft without a live track.
  Plan* oldest = nullptr;
  for (auto& p : plans_)
    if (p.valid && p.ledger->track_slot == kNoSlot && (oldest == nullptr || p.stored_ns < oldest->stored_ns))
      oldest = &p;
  if (oldest == nullptr) return nullptr;
  plans_replaced_.fetch_add(1, std::memory_order_relaxed);
  emit({Event::Kind::kPlanReplaced, 0, l.aircraft_id.load(std::memory_order_relaxed), oldest->input.aircraft_id,
        to_s(now_ns - oldest->stored_ns), {}});
  AircraftLedger& replaced = *oldest->ledger;
  release_plan(replaced);
  Plan* p = &plans_[free_plans_.back()];
  free_plans_.pop_back();
  return p;
}

AircraftLedger* TrackerCore::find_ledger(std::uint32_t id) noexcept {
  const std::uint32_t at = ledger_index_.find(id);
  return at == IdIndex::kNone ? nullptr : &ledgers_[at];
}

AircraftLedger* TrackerCore::ledger_for(std::uint32_t id, std::int64_t now_ns) noexcept {
  if (AircraftLedger* l = find_ledger(id)) return l;
  AircraftLedger* take = nullptr;
  if (!free_ledgers_.empty()) {
    take = &ledgers_[free_ledgers_.back()];
    free_ledgers_.pop_back();
  } else {
    // The table is full: reclaim the longest-silent ledger of an aircraft
    // with no track and no plan, silent for expire_after_s; its counts stay
    // in reclaimed_.
    for (std::size_t i = 0; i < max_ledgers_; ++i) {
      AircraftLedger& l = ledgers_[i];
      if (!l.active.load(std::memory_order_relaxed) && !l.has_plan() && now_ns - l.last_active_ns >= expire_ns_ &&
          (take == nullptr || l.last_active_ns < take->last_active_ns))
        take = &l;
    }
    if (take == nullptr) return nullptr;
    reclaim(*take);
    ledgers_reclaimed_.fetch_add(1, std::memory_order_relaxed);
    const std::uint32_t old_id = take->aircraft_id.load(std::memory_order_relaxed);
    ledger_index_.erase(old_id);
    emit({Event::Kind::kLedgerReclaimed, 0, id, old_id, to_s(now_ns - take->last_active_ns), {}});
  }
  take->in_use.store(false, std::memory_order_release);
  take->aircraft_id.store(id, std::memory_order_relaxed);
  take->retired = false;
  take->track_slot = kNoSlot;
  take->plan_slot = kNoSlot;
  take->plan_revision.store(0, std::memory_order_relaxed);
  take->owner = 0;
  take->last_active_ns = now_ns;
  take->in_use.store(true, std::memory_order_release);
  ledger_index_.insert(id, static_cast<std::uint32_t>(take - ledgers_.get()));
  return take;
}

void TrackerCore::reclaim(AircraftLedger& l) noexcept {
  send_queued();  // a queued command of l's aircraft counts in l before its counts move
  const auto move = [](std::atomic<std::uint64_t>& from, std::atomic<std::uint64_t>& to) {
    to.fetch_add(from.exchange(0, std::memory_order_relaxed), std::memory_order_relaxed);
  };
  l.lateral = {};
  move(l.received, reclaimed_.received);
  for (std::size_t k = 0; k < kSampleFates; ++k) move(l.by_fate[k], reclaimed_.by_fate[k]);
  move(l.commands, reclaimed_.commands);
  move(l.coasted, reclaimed_.coasted);
  move(l.lost_ticks, reclaimed_.lost_ticks);
  move(l.transitions, reclaimed_.transitions);
  move(l.reacquisitions, reclaimed_.reacquisitions);
  for (std::size_t k = 0; k < kTrackStates; ++k) move(l.commands_by_state[k], reclaimed_.commands_by_state[k]);
  l.last_seq.store(0, std::memory_order_relaxed);
  l.last_cmd_rad.store(0.0, std::memory_order_relaxed);
}

SampleFate TrackerCore::admit(const RadarInput& s, const RadarMeasurement& m, std::int64_t now_ns, Track** track,
                              AircraftLedger** ledger, AircraftTrack::Output* out) noexcept {
  // A ledger is taken for an id only when its sample would start a track:
  // garbage under random ids cannot fill the table (it is counted as
  // unattributed).
  *ledger = find_ledger(s.aircraft_id);
  *track = *ledger != nullptr ? track_of(**ledger) : nullptr;
  // Checks in order (aircraft_track.hpp); nothing reaches a filter before
  // every one has passed.
  const SampleFate checked = check_measurement(m, prototype_.params().validation);
  if (checked != SampleFate::kUsed) return checked;
  if (*track == nullptr) {
    if (*ledger == nullptr && config_.accept_unknown) *ledger = ledger_for(s.aircraft_id, now_ns);
    if (*ledger != nullptr && (*ledger)->retired) {
      if (now_ns - (*ledger)->last_active_ns < expire_ns_) return SampleFate::kRetired;
      (*ledger)->retired = false;  // silent since: a new approach
    }
    if (!config_.accept_unknown && (*ledger == nullptr || !(*ledger)->has_plan())) return SampleFate::kUnknownAircraft;
    if (*ledger == nullptr || (*track = create(s, m, *ledger, now_ns)) == nullptr) return SampleFate::kTableFull;
  } else if (const SampleFate fed = check_feed(**track, s, now_ns); fed != SampleFate::kUsed) {
    return fed;
  }
  return (*track)->track.on_sample(m, out);
}

SampleFate TrackerCore::check_feed(Track& t, const RadarInput& s, std::int64_t now_ns) noexcept {
  const auto& st = t.track.status();
  const bool lost = st.state == TrackState::kLost;
  AircraftLedger& l = *t.ledger;
  if (l.owner != 0 && s.writer != 0 && s.writer != l.owner) {
    if (!lost) return SampleFate::kForeignWriter;
    emit({Event::Kind::kOwnerChanged, 0, t.id, s.seq, 0.0, {}});
    l.owner = s.writer;  // the owner fell silent: a restarted radar is a new writer
  }
  if (!lost && s.seq > st.last_used_seq && s.seq - st.last_used_seq > allowed_jump(t, now_ns))
    return SampleFate::kSequenceJump;
  return SampleFate::kUsed;
}

std::uint64_t TrackerCore::allowed_jump(const Track& t, std::int64_t now_ns) const noexcept {
  const std::int64_t elapsed_ns = std::max<std::int64_t>(0, now_ns - t.last_sample_ns);
  const std::uint64_t allowed =
      static_cast<std::uint64_t>((elapsed_ns + period_ns_ - 1) / period_ns_) + late_slots_ + 1;
  return t.lockstep ? std::max(allowed, lost_slots_) : allowed;  // a lockstep radar's time is its own
}

void TrackerCore::on_sample(const RadarInput& s, std::int64_t now_ns) noexcept {
  const std::int64_t start = clock_.now_ns();
  age_ns_.push(static_cast<std::uint32_t>(std::clamp<std::int64_t>(s.age_ns, 0, 0xFFFFFFFF)));
  age_buckets_.observe_ns(s.age_ns);
  const RadarMeasurement m{s.seq, s.altitude_m, s.range_m, to_s(s.age_ns)};
  Track* track = nullptr;
  AircraftLedger* ledger = nullptr;
  AircraftTrack::Output out;
  const SampleFate fate = admit(s, m, now_ns, &track, &ledger, &out);
  (ledger != nullptr ? *ledger : unattributed_).count(fate);
  if (ledger != nullptr) ledger->last_active_ns = now_ns;
  if (is_rejection(fate))
    emit({Event::Kind::kRejected, static_cast<std::uint8_t>(fate), s.aircraft_id, s.seq, s.altitude_m, {}});
  if (fate != SampleFate::kUsed) {
    // A lockstep radar that got no answer sends the same sample again (its
    // command can be lost while our writer has yet to match its reader):
    // the owner's duplicate of the sample the last command answers gets that
    // command again, and nothing moves (no tick, no filter step).
    if (track != nullptr && track->lockstep && fate == SampleFate::kDuplicate && track->commanded &&
        s.writer == ledger->owner && track->last_command.answers_seq == s.seq) {
      resent_.fetch_add(1, std::memory_order_relaxed);
      hand_over({track->last_command, track->ledger, false});
      return;
    }
    // A lockstep radar waits for an answer to every slot it sends, and a
    // refused sample still marks its slot: coast to it at once, as the
    // deadline would in real time, but released by the sample.
    // Not for a foreign writer's sample. The coast is bounded whatever the
    // seq (a NaN a billion slots on passes the lost stretch at once), and a
    // jump beyond lost_after_s leaves the track lost: the radar's next
    // sample re-acquires it.
    if (track != nullptr && track->lockstep && is_rejection(fate) && fate != SampleFate::kForeignWriter &&
        s.seq > track->track.status().slot)
      coast_to(*track, s.seq, start);
    return;
  }
  if (ledger->owner == 0) ledger->owner = s.writer;  // its last owner was gone: the next writer takes the track
  track->last_measured_at_ns = s.measured_at_ns;
  track->last_sample_ns = start;
  track->next_deadline_ns = start + deadline_ns_;
  schedule(*track);
  publish(*track, out, start);
}

void TrackerCore::on_retire(std::uint32_t id, std::uint64_t writer, std::int64_t now_ns) noexcept {
  AircraftLedger* l = find_ledger(id);
  Track* t = l != nullptr ? track_of(*l) : nullptr;
  // Only the owner retires a live track.
  if (t != nullptr && l->owner != 0 && writer != 0 && writer != l->owner &&
      t->track.status().state != TrackState::kLost) {
    disposes_refused_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kDisposeRefused, 0, id, t->track.status().last_used_seq, 0.0, {}});
    return;
  }
  // A dispose retires a track, nothing else. One of an aircraft without a
  // track (a repeated dispose of an ended approach, as DDS may deliver it
  // after the next approach's plan; or a writer that never flew it) neither
  // refuses the next samples nor takes the plan.
  if (t == nullptr) return;
  retired_.fetch_add(1, std::memory_order_relaxed);
  emit({Event::Kind::kTrackRetired, 0, id, t->track.status().last_used_seq, 0.0, {}});
  drop(*t, false);
  l->retired = true;  // until a new plan for it arrives, or expire_after_s of silence
  l->retired_ns = now_ns;
  l->last_active_ns = now_ns;
  release_plan(*l);  // the approach is over: its plan goes (a new approach brings its own)
}

void TrackerCore::on_writers_gone(std::uint32_t id, std::uint64_t writer, std::int64_t now_ns) noexcept {
  AircraftLedger* l = find_ledger(id);
  if (l == nullptr || l->owner == 0 || (writer != 0 && writer != l->owner)) return;
  Track* t = track_of(*l);
  writers_gone_.fetch_add(1, std::memory_order_relaxed);
  emit({Event::Kind::kWriterGone, static_cast<std::uint8_t>(t != nullptr && t->lockstep), id,
        t != nullptr ? t->track.status().last_used_seq : 0, 0.0, {}});
  l->owner = 0;
  l->last_active_ns = now_ns;
  if (t != nullptr && t->lockstep) drop(*t, false);
}

TrackerCore::Track* TrackerCore::find(std::uint32_t id) noexcept {
  const AircraftLedger* l = find_ledger(id);
  return l != nullptr ? track_of(*l) : nullptr;
}

TrackerCore::Track* TrackerCore::create(const RadarInput& s, const RadarMeasurement& first, AircraftLedger* ledger,
                                        std::int64_t now_ns) noexcept {
  const std::uint32_t id = s.aircraft_id;
  if (free_tracks_.empty()) return nullptr;
  const std::uint32_t slot = free_tracks_.back();
  free_tracks_.pop_back();
  {
    Track& t = tracks_[slot];
    // A copy of the prototype, validated when it was built: no check, no throw here.
    t.track = prototype_;
    t.track.start(first);
    t.id = id;
    t.active = true;
    t.lockstep = false;
    t.ledger = ledger;
    t.last_state = TrackState::kAcquiring;
    t.command_seq = 0;
    t.commanded = false;
    t.last_sample_ns = now_ns;
    t.next_deadline_ns = now_ns + deadline_ns_;
    t.approach = false;
    ledger->track_slot = slot;
    ledger->approach_phase.store(-1, std::memory_order_relaxed);
    if (const Plan* p = plan_of(*ledger)) apply_plan(t, p->input);
    schedule(t);
    ledger->owner = s.writer;  // the writer whose sample made the track owns it
    ledger->state.store(static_cast<int>(TrackState::kAcquiring), std::memory_order_relaxed);
    ledger->state_since_ns.store(now_ns, std::memory_order_relaxed);
    ledger->active.store(true, std::memory_order_release);
    active_tracks_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kTrackCreated, 0, id, first.seq, first.altitude_m, {}});
    return &t;
  }
}

void TrackerCore::drop(Track& t, bool silent) noexcept {
  Command last;
  last.aircraft_id = t.id;
  last.seq = ++t.command_seq;
  last.state = TrackState::kLost;
  last.answers_seq = kAnswersNoSample;  // it answers no sample
  hand_over({last, t.ledger, true});
  t.active = false;
  schedule(t);  // off the heap
  free_tracks_.push_back(t.ledger->track_slot);
  t.ledger->track_slot = kNoSlot;
  active_tracks_.fetch_sub(1, std::memory_order_relaxed);
  t.ledger->state.store(static_cast<int>(TrackState::kLost), std::memory_order_relaxed);
  t.ledger->active.store(false, std::memory_order_release);
  if (silent) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kTrackDropped, 0, t.id, t.track.status().last_used_seq, 0.0, {}});
  }
}

void TrackerCore::publish(Track& t, const AircraftTrack::Output& o, std::int64_t start_ns) noexcept {
  AircraftLedger& l = *t.ledger;
  Command cmd = command_of(o, t.id, ++t.command_seq, t.last_measured_at_ns);
  if (t.approach) monitor_approach(t, o, cmd);
  t.last_command = cmd;
  t.commanded = true;
  hand_over({cmd, &l, false});
  const auto& st = t.track.status();
  if (o.state != t.last_state) {
    const std::int64_t since = l.state_since_ns.load(std::memory_order_relaxed);
    emit({Event::Kind::kStateChanged, static_cast<std::uint8_t>(o.state), t.id, o.slot, to_s(start_ns - since), {}});
    l.state_since_ns.store(start_ns, std::memory_order_relaxed);
    t.last_state = o.state;
  }
  l.state.store(static_cast<int>(o.state), std::memory_order_relaxed);
  l.transitions.store(st.transitions, std::memory_order_relaxed);
  l.reacquisitions.store(st.reacquisitions, std::memory_order_relaxed);
  l.last_seq.store(st.last_used_seq, std::memory_order_relaxed);
  l.last_cmd_rad.store(cmd.pitch_cmd_rad, std::memory_order_relaxed);
  ticks_.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t compute = clock_.now_ns() - start_ns;
  if (compute > period_ns_) {
    overruns_.fetch_add(1, std::memory_order_relaxed);
    emit({Event::Kind::kOverrun, 0, t.id, cmd.seq, static_cast<double>(compute), {}});
  }
  compute_ns_.push(static_cast<std::uint32_t>(std::clamp<std::int64_t>(compute, 0, 0xFFFFFFFF)));
  compute_buckets_.observe_ns(compute);
}

void TrackerCore::hand_over(const Outgoing& out) noexcept {
  if (send_timing_ == SendTiming::kInTick) return send(out);
  if (outbox_.size() == outbox_.capacity()) send_queued();
  outbox_.push_back(out);
}

void TrackerCore::send_queued() noexcept {
  for (const Outgoing& out : outbox_) send(out);
  outbox_.clear();
}

void TrackerCore::send(const Outgoing& out) noexcept {
  const std::int64_t start = clock_.now_ns();
  const bool sent = out.final ? sink_.send_final(out.cmd) : sink_.send(out.cmd);
  send_ns_.push(static_cast<std::uint32_t>(std::clamp<std::int64_t>(clock_.now_ns() - start, 0, 0xFFFFFFFF)));
  if (!sent) {
    write_failures_.fetch_add(1, std::memory_order_relaxed);
    if (!out.final) emit({Event::Kind::kWriteFailed, 0, out.cmd.aircraft_id, out.cmd.seq, 0.0, {}});
  } else if (!out.final) {
    out.ledger->commands.fetch_add(1, std::memory_order_relaxed);
    out.ledger->commands_by_state[static_cast<std::size_t>(out.cmd.state)].fetch_add(1, std::memory_order_relaxed);
  }
}

void TrackerCore::coast_to(Track& t, std::uint64_t slot, std::int64_t start_ns) noexcept {
  AircraftTrack::Output o;
  while (t.track.status().slot < slot && t.track.status().state != TrackState::kLost) o = t.track.coast();
  if (t.track.status().slot < slot) {
    t.track.pass_lost(slot - 1);
    o = t.track.coast();
  }
  publish_coasting(t, o, start_ns, false);
}

void TrackerCore::publish_coasting(Track& t, const AircraftTrack::Output& o, std::int64_t start_ns,
                                   bool on_deadline) noexcept {
  if (o.state == TrackState::kLost) {
    lost_ticks_.fetch_add(1, std::memory_order_relaxed);
    t.ledger->lost_ticks.fetch_add(1, std::memory_order_relaxed);
  } else {
    if (on_deadline) deadline_misses_.fetch_add(1, std::memory_order_relaxed);
    coasted_.fetch_add(1, std::memory_order_relaxed);
    t.ledger->coasted.fetch_add(1, std::memory_order_relaxed);
  }
  publish(t, o, start_ns);
}

void TrackerCore::coast_due(std::int64_t now_ns) noexcept {
  // Only the tracks whose deadline or expiry has come, earliest first. A
  // lockstep radar waits for us: its tracks are not on the heap (their slots
  // are released by their samples only, and a skipped one is coasted when
  // the next sample shows it).
  while (!deadlines_.empty() && deadlines_.top_ns() <= now_ns) {
    Track& t = tracks_[deadlines_.top()];
    // Several deadlines may have passed (a stalled process): one tick each,
    // so the filters' time stays the radar's.
    while (config_.coast_enabled && now_ns >= t.next_deadline_ns && !t.track.expired()) {
      const std::int64_t start = clock_.now_ns();
      const auto o = t.track.coast();
      t.next_deadline_ns += period_ns_;
      publish_coasting(t, o, start, true);
    }
    if (t.track.expired() || now_ns - t.last_sample_ns >= expire_ns_) drop(t, true);
    else schedule(t);
  }
}

void TrackerCore::emit(const Event& e) noexcept {
  if (!events_.push(e)) events_lost_.fetch_add(1, std::memory_order_relaxed);
}

void TrackerCore::drain_events(const std::function<void(const Event&)>& sink) { events_.consume_all(sink); }

TrackerCore::PeriodTiming TrackerCore::drain_timing() {
  PeriodTiming p;
  compute_ns_.consume_all([&](std::uint32_t v) {
    p.compute_ns.push_back(v);
    compute_hist_.record(v);
  });
  age_ns_.consume_all([&](std::uint32_t v) {
    p.age_ns.push_back(v);
    age_hist_.record(v);
  });
  send_ns_.consume_all([&](std::uint32_t v) { send_hist_.record(v); });
  return p;
}

TrackerCore::Totals TrackerCore::totals() const {
  Totals t{};
  t.ticks = ticks_.load();
  t.overruns = overruns_.load();
  t.deadline_misses = deadline_misses_.load();
  t.coasted_ticks = coasted_.load();
  t.dropped = dropped_.load();
  t.retired = retired_.load();
  t.write_failures = write_failures_.load();
  t.lost_ticks = lost_ticks_.load();
  t.events_lost = events_lost_.load();
  t.plans_accepted = plans_accepted_.load();
  t.plans_rejected = plans_rejected_.load();
  t.plans_replaced = plans_replaced_.load();
  t.disposes_refused = disposes_refused_.load();
  t.ledgers_reclaimed = ledgers_reclaimed_.load();
  t.writers_gone = writers_gone_.load();
  t.commands_resent = resent_.load();
  auto add = [&](const AircraftLedger& l) {
    const auto x = l.snapshot();
    t.samples.received += x.received;
    for (std::size_t k = 0; k < kSampleFates; ++k) t.samples.by_fate[k] += x.by_fate[k];
  };
  for (const auto& l : ledgers())
    if (l.in_use.load(std::memory_order_acquire)) add(l);
  add(unattributed_);
  add(reclaimed_);
  return t;
}

}  // namespace als::tracker
