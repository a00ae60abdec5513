// The tracker's core without DDS: its table, ledgers, plans, retirement,
// coasting by deadline and expiry, on a manual clock. This suite links the
// core alone (no DDS library, no wire types): tests/core_alone_check.py
// checks its build lines.

#include "als/tracker/core.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "als/tracker/core_config.hpp"
#include "als/units.hpp"
#include "als/tracker/loop_stages.hpp"

namespace als::tracker {
namespace {

class ManualClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override { return now; }
  std::int64_t now{1'000'000'000};
};

class RecordingSink final : public CommandSink {
 public:
  bool send(const Command& c) noexcept override {
    sent.push_back(c);
    order.push_back({c.aircraft_id, c.seq});
    return !fail;
  }
  bool send_final(const Command& c) noexcept override {
    finals.push_back(c);
    order.push_back({c.aircraft_id, c.seq});
    return !fail;
  }
  std::vector<Command> sent, finals;
  std::vector<std::pair<std::uint32_t, std::uint64_t>> order;  //!< {aircraft, seq} of both, as sent
  bool fail{false};
};

constexpr std::int64_t kPeriodNs = 50'000'000;  // model.md's Δt = 0.05 s
// The fixture's tables: small, so the tests fill them.
constexpr std::size_t kMaxAircraft = 64;
constexpr std::size_t kMaxLedgers = 256;

CoreConfig small_tables() {
  CoreConfig c;
  c.tables.max_aircraft = kMaxAircraft;
  c.tables.max_ledgers = kMaxLedgers;
  return c;
}

//! Which of the tracker's two cores a fixture runs.
enum class Axis { kPitch, kLateral };

struct Fixture {
  explicit Fixture(CoreConfig c = small_tables(), SendTiming sends = SendTiming::kInTick, Axis axis = Axis::kPitch)
      : config(finalized(c)),
        core(axis == Axis::kLateral ? config.lateral_core_settings() : config.core_settings(), sink, clock, sends) {}
  static CoreConfig finalized(CoreConfig c) {
    c.finalize();
    return c;
  }
  // Sample seq of aircraft id at the clock's now, from writer; a steady
  // aircraft at 100 m, 1 ms old on arrival.
  void sample(std::uint32_t id, std::uint64_t seq, std::optional<double> altitude_m = std::nullopt,
              std::uint64_t writer = 1, std::int64_t age_ns = 1'000'000) {
    const double z = altitude_m ? *altitude_m : 100.0 + 0.01 * std::sin(0.7 * static_cast<double>(seq));
    core.on_sample({id, seq, 1000 + static_cast<std::int64_t>(seq), z, 1000.0, age_ns, writer}, clock.now);
  }
  SampleFate last_fate_of(std::uint32_t id) {
    SampleFate f = SampleFate::kUsed;
    for (const auto& e : events())
      if (e.aircraft_id == id && e.kind == Event::Kind::kRejected) f = static_cast<SampleFate>(e.detail);
    return f;
  }
  void advance(std::int64_t ns) { clock.now += ns; }
  std::vector<Event> events() {
    std::vector<Event> out;
    core.drain_events([&](const Event& e) { out.push_back(e); });
    return out;
  }
  const AircraftLedger* ledger(std::uint32_t id) const {
    for (const auto& l : core.ledgers())
      if (l.in_use.load() && l.aircraft_id.load() == id) return &l;
    return nullptr;
  }
  CoreConfig config;
  ManualClock clock;
  RecordingSink sink;
  TrackerCore core;
};

PlanInput hold_plan(std::uint32_t id, double start_m = 100.0) {
  PlanInput p;
  p.aircraft_id = id;
  p.revision = 1;
  p.reference.kind = Reference::Kind::kHold;
  p.reference.start_m = start_m;
  return p;
}

TEST(TrackerCore, UsedSampleMakesOneCommandAnsweringIt) {
  Fixture f;
  f.sample(7, 0);
  ASSERT_EQ(f.sink.sent.size(), 1U);
  const auto& c = f.sink.sent[0];
  EXPECT_EQ(c.aircraft_id, 7U);
  EXPECT_EQ(c.seq, 1U);
  EXPECT_EQ(c.answers_seq, 0U);
  EXPECT_EQ(c.answers_measured_at_ns, 1000);
  EXPECT_EQ(c.state, TrackState::kAcquiring);
  EXPECT_EQ(f.core.active_tracks(), 1U);
}

TEST(TrackerCore, LedgerBalancesOverEveryFate) {
  Fixture f;
  for (std::uint64_t n = 0; n < 10; ++n) {
    f.sample(1, n);
    f.advance(kPeriodNs);
  }
  f.sample(1, 9);                            // duplicate
  f.sample(1, 3);                            // old sequence
  f.sample(1, 10, std::nan(""));             // non-finite
  f.sample(1, 11, 1e9);                      // out of range
  const auto t = f.core.totals();
  EXPECT_EQ(t.samples.received, 14U);
  EXPECT_EQ(t.samples.of(SampleFate::kUsed), 10U);
  EXPECT_EQ(t.samples.of(SampleFate::kDuplicate), 1U);
  EXPECT_EQ(t.samples.of(SampleFate::kOldSequence), 1U);
  EXPECT_EQ(t.samples.of(SampleFate::kNonFinite), 1U);
  EXPECT_EQ(t.samples.of(SampleFate::kOutOfRange), 1U);
  EXPECT_TRUE(t.samples.balanced());
  EXPECT_TRUE(f.ledger(1)->snapshot().balanced());
  EXPECT_EQ(f.ledger(1)->commands.load(), 10U);
  std::size_t rejected_events = 0;
  for (const auto& e : f.events()) rejected_events += e.kind == Event::Kind::kRejected ? 1U : 0U;
  EXPECT_EQ(rejected_events, 4U);
}

TEST(TrackerCore, UnknownAircraftRefusedWithoutPlan) {
  CoreConfig c;
  c.accept_unknown = false;
  Fixture f(c);
  f.sample(5, 0);
  EXPECT_TRUE(f.sink.sent.empty());
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUnknownAircraft), 1U);
  // An id without a ledger is accounted as unattributed: random ids cannot fill the table.
  EXPECT_EQ(f.core.unattributed().snapshot().of(SampleFate::kUnknownAircraft), 1U);
  f.core.on_plan(hold_plan(5));
  f.sample(5, 1);
  ASSERT_EQ(f.sink.sent.size(), 1U);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 1U);
  EXPECT_TRUE(f.core.totals().samples.balanced());
}

TEST(TrackerCore, TableFullIsCountedNotDropped) {
  Fixture f;
  for (std::uint32_t id = 1; id <= kMaxAircraft; ++id) f.sample(id, 0);
  EXPECT_EQ(f.core.active_tracks(), kMaxAircraft);
  f.sample(kMaxAircraft + 1, 0);
  EXPECT_EQ(f.core.active_tracks(), kMaxAircraft);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kTableFull), 1U);
  EXPECT_EQ(f.ledger(kMaxAircraft + 1)->snapshot().of(SampleFate::kTableFull), 1U);
  EXPECT_TRUE(f.core.totals().samples.balanced());
}

TEST(TrackerCore, RetireSendsTheLastCommandAndRefusesUntilANewPlan) {
  Fixture f;
  f.core.on_plan(hold_plan(3));
  f.sample(3, 0);
  f.core.on_retire(3, 1, f.clock.now);
  ASSERT_EQ(f.sink.finals.size(), 1U);
  EXPECT_EQ(f.sink.finals[0].aircraft_id, 3U);
  EXPECT_EQ(f.sink.finals[0].state, TrackState::kLost);
  EXPECT_EQ(f.sink.finals[0].seq, 2U);  // after the one command it answered
  EXPECT_EQ(f.sink.finals[0].answers_seq, kAnswersNoSample);
  EXPECT_EQ(f.core.active_tracks(), 0U);
  EXPECT_EQ(f.core.totals().retired, 1U);
  f.sample(3, 1);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kRetired), 1U);
  f.core.on_plan(hold_plan(3));  // back in the approach
  f.sample(3, 2);
  EXPECT_EQ(f.core.active_tracks(), 1U);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 2U);
}

TEST(TrackerCore, AnApproachPlanMadeForAnotherGeometryIsRefusedNamingBoth) {
  Fixture f;  // the tracker flies the runway's geometry
  auto plan = hold_plan(6);
  plan.approach = true;
  plan.geometry = ApproachGeometryParams::carrier();
  plan.geometry_digest = geometry_digest(plan.geometry);
  f.core.on_plan(plan);
  EXPECT_EQ(f.core.totals().plans_rejected, 1U);
  std::string why;
  for (const auto& e : f.events())
    if (e.kind == Event::Kind::kPlanRejected) why = e.text.data();
  EXPECT_NE(why.find("made for carrier 3.5° aim"), std::string::npos) << why;
  EXPECT_NE(why.find("this tracker flies runway 3° aim 305 m"), std::string::npos) << why;
  // The same four named values but another setting: refused all the same.
  plan.geometry = f.config.approach.guidance.geometry;
  auto other = plan.geometry;
  other.flare_height_m += 1.0;
  plan.geometry_digest = geometry_digest(other);
  f.core.on_plan(plan);
  EXPECT_EQ(f.core.totals().plans_rejected, 2U);
  // Made for this tracker's geometry, or not stated: taken.
  plan.geometry_digest = geometry_digest(f.config.approach.guidance.geometry);
  f.core.on_plan(plan);
  plan.aircraft_id = 7;
  plan.geometry_digest = 0;
  f.core.on_plan(plan);
  EXPECT_EQ(f.core.totals().plans_accepted, 2U);
}

TEST(TrackerCore, InvalidPlanIsCountedAndLoggedWithItsReason) {
  Fixture f;
  auto bad = hold_plan(4);
  bad.reference.kind = Reference::Kind::kSine;
  bad.reference.sine_frequency_rad_s = -1.0;
  f.core.on_plan(bad);
  const auto t = f.core.totals();
  EXPECT_EQ(t.plans_rejected, 1U);
  EXPECT_EQ(t.plans_accepted, 0U);
  const auto ev = f.events();
  ASSERT_EQ(ev.size(), 1U);
  EXPECT_EQ(ev[0].kind, Event::Kind::kPlanRejected);
  EXPECT_EQ(ev[0].aircraft_id, 4U);
  EXPECT_GT(std::strlen(ev[0].text.data()), 0U) << "the reason is carried to the log";
  EXPECT_NE(std::string(ev[0].text.data()).find("sine"), std::string::npos) << ev[0].text.data();
}

TEST(TrackerCore, AnApproachPlanRunsThePhasesOnTheAircraftsReports) {
  Fixture f;
  auto bad = hold_plan(6);
  bad.approach = true;
  bad.deck_phase_rad = std::nan("");
  f.core.on_plan(bad);
  EXPECT_EQ(f.core.totals().plans_rejected, 1U) << "a NaN deck phase is refused";
  auto ev = f.events();
  ASSERT_EQ(ev.size(), 1U);
  EXPECT_NE(std::string(ev[0].text.data()).find("deck_phase_rad"), std::string::npos) << ev[0].text.data();

  auto plan = hold_plan(6);
  plan.approach = true;
  plan.lockstep = true;
  f.core.on_plan(plan);
  ReportInput report{6, 0, false, false, false};
  for (std::uint64_t n = 0; n < 10; ++n) {
    f.core.on_report(report);
    f.sample(6, n, 100.0 + 0.001 * static_cast<double>(n));
    ASSERT_FALSE(f.sink.sent.empty());
    const auto& c = f.sink.sent.back();
    EXPECT_TRUE(c.approach);
    // The aircraft couples once the ground is ready, and flies from the next command on.
    if (c.phase != ApproachPhase::kAcquired) report.flying_commands = report.coupled, report.coupled = true;
    f.advance(kPeriodNs);
  }
  // The fixture's range (1000 m) is past the runway's aim point: t_go < 0, so
  // the 10-second phase follows at once, and the window (12.5 s .. 1.5 s) is closed.
  EXPECT_EQ(f.sink.sent.back().phase, ApproachPhase::kTenSecond);
  EXPECT_EQ(f.sink.sent[0].phase, ApproachPhase::kAcquired);
  report.on_ground = true;
  f.core.on_report(report);
  const AircraftLedger* l = f.ledger(6);
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->approach_phase.load(), static_cast<int>(ApproachPhase::kTouchdown)) << "a touchdown is taken at once";
  EXPECT_EQ(l->approach_transitions.load(), 5U) << "ready, coupled, command control, 10-second, touchdown";
  std::vector<ApproachPhase> logged;
  for (const auto& e : f.events())
    if (e.kind == Event::Kind::kApproachPhase) logged.push_back(static_cast<ApproachPhase>(e.detail));
  EXPECT_EQ(logged, (std::vector<ApproachPhase>{ApproachPhase::kReady, ApproachPhase::kCoupled,
                                                ApproachPhase::kCommandControl, ApproachPhase::kTenSecond,
                                                ApproachPhase::kTouchdown}));
}

TEST(TrackerCore, DeadlineReleasesACoastingTick) {
  Fixture f;
  for (std::uint64_t n = 0; n < 10; ++n) {
    f.sample(1, n);
    f.advance(kPeriodNs);
  }
  const std::size_t before = f.sink.sent.size();
  // The next sample is late: Δt + margin (25 ms) after the last tick passes.
  f.advance(25'000'000 - 1);
  f.core.coast_due(f.clock.now);
  EXPECT_EQ(f.sink.sent.size(), before) << "not before the deadline";
  f.advance(1);
  EXPECT_EQ(f.core.next_wake_ns(f.clock.now, 1'000'000'000), f.clock.now);
  f.core.coast_due(f.clock.now);
  ASSERT_EQ(f.sink.sent.size(), before + 1);
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kCoasting);
  EXPECT_EQ(f.core.totals().deadline_misses, 1U);
  EXPECT_EQ(f.ledger(1)->coasted.load(), 1U);
}

TEST(TrackerCore, LockstepPlanReleasesTicksBySamplesOnly) {
  Fixture f;
  auto plan = hold_plan(2);
  plan.lockstep = true;
  f.core.on_plan(plan);
  for (std::uint64_t n = 0; n < 10; ++n) f.sample(2, n);
  const std::size_t before = f.sink.sent.size();
  f.advance(60'000'000'000);  // a minute's stall: longer than lost and expiry
  f.core.coast_due(f.clock.now);
  EXPECT_EQ(f.sink.sent.size(), before);
  EXPECT_EQ(f.core.active_tracks(), 1U);
  f.sample(2, 10);
  ASSERT_EQ(f.sink.sent.size(), before + 1);
  EXPECT_NE(f.sink.sent.back().state, TrackState::kCoasting);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 11U);
}

TEST(TrackerCore, LockstepRefusedSampleIsAnsweredByACoastingTickForItsSlot) {
  Fixture f;
  auto plan = hold_plan(2);
  plan.lockstep = true;
  f.core.on_plan(plan);
  for (std::uint64_t n = 0; n < 10; ++n) f.sample(2, n);
  const std::size_t before = f.sink.sent.size();
  f.sample(2, 10, std::nan(""));  // refused: its slot is answered at once
  ASSERT_EQ(f.sink.sent.size(), before + 1);
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kCoasting);
  EXPECT_EQ(f.sink.sent.back().answers_seq, 9U) << "the prediction from the last used sample";
  f.sample(2, 10, std::nan(""));  // the same slot again: nothing new to answer
  EXPECT_EQ(f.sink.sent.size(), before + 1);
  f.sample(2, 13, std::nan(""));  // slots 11 and 12 skipped: coasted through, one tick for 13
  EXPECT_EQ(f.sink.sent.size(), before + 2);
  f.sample(2, 14);
  EXPECT_EQ(f.sink.sent.size(), before + 3);
  EXPECT_EQ(f.sink.sent.back().answers_seq, 14U);
  EXPECT_EQ(f.core.totals().deadline_misses, 0U) << "no deadline in lockstep";
  EXPECT_EQ(f.ledger(2)->coasted.load(), 2U);
}

TEST(TrackerCore, RealTimeRefusedSampleWaitsForTheDeadline) {
  Fixture f;
  for (std::uint64_t n = 0; n < 10; ++n) f.sample(1, n);
  const std::size_t before = f.sink.sent.size();
  f.sample(1, 10, std::nan(""));
  EXPECT_EQ(f.sink.sent.size(), before) << "without lockstep the deadline releases the coasting tick";
}

TEST(TrackerCore, SilentTrackExpiresAndKeepsItsLedger) {
  Fixture f;
  f.sample(9, 0);
  f.advance(static_cast<std::int64_t>(f.config.track.expire_after_s * 1e9));
  f.core.coast_due(f.clock.now);
  EXPECT_EQ(f.core.active_tracks(), 0U);
  EXPECT_EQ(f.core.totals().dropped, 1U);
  ASSERT_EQ(f.sink.finals.size(), 1U);
  EXPECT_EQ(f.ledger(9)->snapshot().received, 1U);
}

TEST(TrackerCore, WriteFailuresAreCounted) {
  Fixture f;
  f.sink.fail = true;
  f.sample(1, 0);
  EXPECT_EQ(f.core.totals().write_failures, 1U);
  EXPECT_EQ(f.ledger(1)->commands.load(), 0U);
}

// Deferred sends: the commands of a take are the shell's to send, after the
// computes, and they are the same commands in the same order.
TEST(TrackerCore, DeferredSendsAreTheSameCommandsInTheSameOrderOnceSent) {
  Fixture now, later(small_tables(), SendTiming::kDeferred);
  for (Fixture* f : {&now, &later}) f->core.on_plan(hold_plan(3));
  for (std::uint64_t n = 0; n < 12; ++n) {
    const std::size_t before = later.sink.order.size();
    for (Fixture* f : {&now, &later}) {
      for (std::uint32_t id = 1; id <= 3; ++id) f->sample(id, n, 100.0 + 0.05 * static_cast<double>(n * id));
      if (n == 11) f->core.on_retire(3, 1, f->clock.now);  // its last command queued behind its data
    }
    EXPECT_EQ(later.sink.order.size(), before) << "nothing leaves before send_queued()";
    later.core.send_queued();
    EXPECT_EQ(later.sink.order.size(), now.sink.order.size());
    for (Fixture* f : {&now, &later}) f->advance(kPeriodNs);
  }
  ASSERT_EQ(later.sink.order, now.sink.order);
  ASSERT_EQ(later.sink.sent.size(), now.sink.sent.size());
  for (std::size_t k = 0; k < now.sink.sent.size(); ++k) {
    EXPECT_EQ(std::memcmp(&later.sink.sent[k].pitch_cmd_rad, &now.sink.sent[k].pitch_cmd_rad, sizeof(double)), 0) << k;
    EXPECT_EQ(later.sink.sent[k].state, now.sink.sent[k].state) << k;
  }
  ASSERT_EQ(later.sink.finals.size(), 1U);
  EXPECT_EQ(later.sink.order.back(), (std::pair<std::uint32_t, std::uint64_t>{3, 13})) << "the final after its data";
  for (std::uint32_t id = 1; id <= 3; ++id) {
    EXPECT_EQ(later.ledger(id)->commands.load(), now.ledger(id)->commands.load()) << id;
    for (std::size_t s = 0; s < kTrackStates; ++s)
      EXPECT_EQ(later.ledger(id)->commands_by_state[s].load(), now.ledger(id)->commands_by_state[s].load()) << id;
  }
  EXPECT_EQ(later.core.send_histogram().count(), 0U) << "timed, and drained by the status thread";
  later.core.drain_timing();
  EXPECT_EQ(later.core.send_histogram().count(), later.sink.order.size()) << "every send timed, the final too";
  EXPECT_EQ(later.core.compute_histogram().count(), later.sink.sent.size());
}

TEST(TrackerCore, DeferredWriteFailuresAreCountedWhenSent) {
  Fixture f(small_tables(), SendTiming::kDeferred);
  f.sink.fail = true;
  f.sample(1, 0);
  EXPECT_EQ(f.core.totals().write_failures, 0U);
  f.core.send_queued();
  EXPECT_EQ(f.core.totals().write_failures, 1U);
  EXPECT_EQ(f.ledger(1)->commands.load(), 0U);
  const auto ev = f.events();
  EXPECT_TRUE(std::any_of(ev.begin(), ev.end(), [](const Event& e) { return e.kind == Event::Kind::kWriteFailed; }));
}

TEST(TrackerCore, PendingParamsApplyToNewTracksOnly) {
  Fixture f;
  f.sample(1, 0);
  auto p = f.config.track_params();
  p.acquire_samples = 1;
  f.core.set_pending_params(p);
  f.core.adopt_pending_params();
  f.sample(2, 0);
  f.sample(2, 1);
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kTracking) << "the new track acquires after one sample";
  f.sample(1, 1);
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kAcquiring) << "the old track keeps its parameters";
}

// New parameters are checked when they are handed over, not when a track
// is made from them on the real-time path: refused ones name the field and
// change nothing.
TEST(TrackerCore, RefusedPendingParamsNameTheFieldAndChangeNothing) {
  Fixture f;
  auto p = f.config.track_params();
  p.acquire_samples = 0;
  try {
    f.core.set_pending_params(p);
    ADD_FAILURE() << "acquire_samples = 0 was taken";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("acquire_samples"), std::string::npos) << e.what();
  }
  f.core.adopt_pending_params();
  f.sample(1, 0);
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kAcquiring) << "the running parameters made the track";
}

// A known but broken or hostile feed (core.hpp's rules).

TEST(TrackerCoreFeed, AnotherWriterCannotFeedOrRetireALiveTrack) {
  Fixture f;
  for (std::uint64_t n = 0; n < 5; ++n, f.advance(kPeriodNs)) f.sample(1, n);
  f.events();
  f.sample(1, 5, 150.0, /*writer=*/2);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kForeignWriter);
  f.core.on_retire(1, /*writer=*/2, f.clock.now);
  EXPECT_EQ(f.core.active_tracks(), 1U) << "a foreign dispose does not retire the track";
  EXPECT_EQ(f.core.totals().disposes_refused, 1U);
  f.sample(1, 5);  // the owner goes on
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 6U);
  // The owner falls silent until the track is lost: another writer (a
  // restarted radar) may take it over.
  for (int k = 0; k < 40; ++k) {
    f.advance(kPeriodNs);
    f.core.coast_due(f.clock.now);
  }
  ASSERT_EQ(f.ledger(1)->state.load(), static_cast<int>(TrackState::kLost));
  f.sample(1, 0, 100.0, /*writer=*/3);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 7U);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kForeignWriter), 1U);
  EXPECT_TRUE(f.core.totals().samples.balanced());
}

TEST(TrackerCoreFeed, ASequenceJumpIsRefusedAndTheRadarGoesOn) {
  Fixture f;
  for (std::uint64_t n = 0; n < 5; ++n, f.advance(kPeriodNs)) f.sample(1, n);
  f.sample(1, 5000);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kSequenceJump);
  const std::size_t commands = f.sink.sent.size();
  f.sample(1, 5);  // not old-sequence: the jump was not taken
  EXPECT_EQ(f.sink.sent.size(), commands + 1);
  EXPECT_EQ(f.sink.sent.back().answers_seq, 5U);
  // What elapsed time and lateness allow passes: 1 s of silence, 20 slots.
  f.advance(20 * kPeriodNs);
  f.sample(1, 26);
  EXPECT_EQ(f.sink.sent.back().answers_seq, 26U);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kSequenceJump), 1U);
}

// A lockstep radar: every slot it sends is answered by one command, whatever
// the gap before it (its seq is its time).
struct LockstepFeed {
  Fixture f;
  std::uint64_t answered{0};  //!< commands so far
  LockstepFeed() {
    auto plan = hold_plan(1);
    plan.lockstep = true;
    f.core.on_plan(plan);
  }
  //! Sends the sample; returns the commands it released.
  std::vector<Command> send(std::uint64_t seq, std::optional<double> z = std::nullopt, std::uint64_t writer = 1) {
    const std::size_t before = f.sink.sent.size();
    f.sample(1, seq, z, writer);
    return {f.sink.sent.begin() + static_cast<std::ptrdiff_t>(before), f.sink.sent.end()};
  }
};

TEST(TrackerCoreFeed, AResentLockstepSampleIsAnsweredAgainAndMovesNothing) {
  // The radar got no answer to sample 4 (its command lost) and sends it
  // again: the same command comes back, no tick is run, and sample 5's
  // command is the one a feed without the copy gets, bit for bit.
  LockstepFeed feed, plain;
  for (std::uint64_t n = 0; n < 5; ++n) {
    ASSERT_EQ(feed.send(n).size(), 1U);
    ASSERT_EQ(plain.send(n).size(), 1U);
  }
  const Command answered = feed.f.sink.sent.back();
  const auto ticks = feed.f.core.totals().ticks;
  const auto again = feed.send(4);
  ASSERT_EQ(again.size(), 1U);
  EXPECT_EQ(again[0].seq, answered.seq);
  EXPECT_EQ(again[0].answers_seq, 4U);
  EXPECT_EQ(again[0].pitch_cmd_rad, answered.pitch_cmd_rad);
  EXPECT_EQ(feed.f.core.totals().ticks, ticks) << "no tick";
  EXPECT_EQ(feed.f.core.totals().commands_resent, 1U);
  EXPECT_EQ(feed.f.last_fate_of(1), SampleFate::kDuplicate);
  EXPECT_TRUE(feed.send(4, std::nullopt, 2).empty()) << "another writer's copy is not answered";
  const auto next = feed.send(5), want = plain.send(5);
  ASSERT_EQ(next.size(), 1U);
  ASSERT_EQ(want.size(), 1U);
  EXPECT_EQ(next[0].seq, want[0].seq);
  EXPECT_EQ(next[0].pitch_cmd_rad, want[0].pitch_cmd_rad);
  EXPECT_EQ(next[0].position_m, want[0].position_m);
  EXPECT_TRUE(feed.f.core.totals().samples.balanced());
}

TEST(TrackerCoreFeed, ALockstepOutageOfAnyLengthIsAnsweredAndReacquired) {
  // lost_after_s = 1 s = 20 slots. Outages of 0.5, 1.5, 3 and 12 s.
  for (const std::uint64_t gap : {10U, 30U, 60U, 240U}) {
    SCOPED_TRACE(gap);
    LockstepFeed feed;
    for (std::uint64_t n = 0; n < 40; ++n) ASSERT_EQ(feed.send(n).size(), 1U);
    const std::uint64_t resume = 40 + gap;
    const auto first = feed.send(resume);
    ASSERT_EQ(first.size(), 1U) << "the first sample after the outage is answered";
    const bool long_outage = static_cast<double>(gap) * 0.05 >= feed.f.config.track.lost_after_s;
    if (long_outage) {
      EXPECT_EQ(feed.f.last_fate_of(1), SampleFate::kSequenceJump);
      EXPECT_EQ(first[0].state, TrackState::kLost) << "longer than lost_after_s: the track is lost";
      const auto next = feed.send(resume + 1);
      ASSERT_EQ(next.size(), 1U);
      EXPECT_EQ(next[0].state, TrackState::kAcquiring) << "the radar's next sample re-acquires";
      EXPECT_EQ(next[0].answers_seq, resume + 1);
      EXPECT_EQ(feed.f.ledger(1)->reacquisitions.load(), 1U);
    } else {
      EXPECT_EQ(first[0].answers_seq, resume) << "a short outage: the filters coast through it";
    }
    for (std::uint64_t n = resume + 2; n < resume + 20; ++n) ASSERT_EQ(feed.send(n).size(), 1U);
    EXPECT_EQ(feed.f.sink.sent.back().state, TrackState::kTracking);
    EXPECT_TRUE(feed.f.core.totals().samples.balanced());
  }
}

TEST(TrackerCoreFeed, ALockstepForgedJumpCostsOneReacquisitionNeverTheRadarsNextSamples) {
  LockstepFeed feed;
  for (std::uint64_t n = 0; n < 20; ++n) feed.send(n);
  // The owner's seq forged 2^63 on: refused, answered (lost), in bounded work.
  const auto forged = feed.send(19 + (std::uint64_t{1} << 63));
  EXPECT_EQ(feed.f.last_fate_of(1), SampleFate::kSequenceJump);
  ASSERT_EQ(forged.size(), 1U);
  EXPECT_EQ(forged[0].state, TrackState::kLost);
  // The radar goes on from 20: re-acquired at once, and tracking again.
  for (std::uint64_t n = 20; n < 40; ++n) {
    const auto c = feed.send(n);
    ASSERT_EQ(c.size(), 1U) << n;
    EXPECT_EQ(c[0].answers_seq, n);
  }
  EXPECT_EQ(feed.f.sink.sent.back().state, TrackState::kTracking);
  // Another writer's forged jump is not even answered.
  EXPECT_TRUE(feed.send(40 + (std::uint64_t{1} << 63), std::nullopt, /*writer=*/9).empty());
  EXPECT_EQ(feed.f.last_fate_of(1), SampleFate::kForeignWriter);
  EXPECT_EQ(feed.send(40).size(), 1U);
  EXPECT_EQ(feed.f.sink.sent.back().state, TrackState::kTracking);
  EXPECT_TRUE(feed.f.core.totals().samples.balanced());
}

TEST(TrackerCoreFeed, ALockstepRefusedSampleFarAheadIsAnsweredInBoundedWork) {
  LockstepFeed feed;
  for (std::uint64_t n = 0; n < 5; ++n) feed.send(n);
  // Refused (non-finite) a few slots on: one coasting tick for that slot.
  const auto near = feed.send(7, std::nan(""));
  ASSERT_EQ(near.size(), 1U);
  EXPECT_EQ(near[0].answers_seq, 4U);
  EXPECT_EQ(near[0].state, TrackState::kCoasting);
  // A billion slots on: one lost tick, at once (not a billion).
  const auto far = feed.send(1'000'000'000, std::nan(""));
  ASSERT_EQ(far.size(), 1U);
  EXPECT_EQ(far[0].state, TrackState::kLost);
  EXPECT_EQ(feed.f.core.totals().samples.of(SampleFate::kNonFinite), 2U);
  // The next good sample re-acquires.
  ASSERT_EQ(feed.send(1'000'000'001).size(), 1U);
  EXPECT_EQ(feed.f.sink.sent.back().state, TrackState::kAcquiring);
}

TEST(TrackerCoreFeed, AGoneLockstepWriterHoldsNothing) {
  LockstepFeed feed;
  for (std::uint64_t n = 0; n < 430; ++n) feed.send(n);
  feed.f.core.on_writers_gone(1, 1, feed.f.clock.now);
  ASSERT_EQ(feed.f.sink.finals.size(), 1U) << "the lockstep track ends with its final command";
  EXPECT_EQ(feed.f.sink.finals[0].answers_seq, kAnswersNoSample) << "which answers no sample";
  EXPECT_EQ(feed.f.core.active_tracks(), 0U);
  EXPECT_EQ(feed.f.core.totals().writers_gone, 1U);
  // The next simulator, another writer, from sample 0.
  const auto c = feed.send(0, std::nullopt, /*writer=*/2);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].answers_seq, 0U);
  EXPECT_EQ(feed.f.core.totals().samples.of(SampleFate::kForeignWriter), 0U);
  // And it owns the track: the old writer's handle is foreign now.
  EXPECT_TRUE(feed.send(1, std::nullopt, /*writer=*/1).empty());
  EXPECT_EQ(feed.f.last_fate_of(1), SampleFate::kForeignWriter);
}

TEST(TrackerCoreFeed, AWriterThatDoesNotOwnTheTrackLeavesItAlone) {
  // The old simulator's writer leaves after the next one took the aircraft.
  LockstepFeed feed;
  for (std::uint64_t n = 0; n < 10; ++n) feed.send(n, std::nullopt, /*writer=*/2);
  feed.f.core.on_writers_gone(1, /*writer=*/1, feed.f.clock.now);
  EXPECT_EQ(feed.f.core.active_tracks(), 1U);
  EXPECT_TRUE(feed.f.sink.finals.empty());
  EXPECT_EQ(feed.f.core.totals().writers_gone, 0U);
  EXPECT_EQ(feed.send(10, std::nullopt, /*writer=*/2).size(), 1U);
}

TEST(TrackerCoreFeed, AGoneRealTimeWriterLeavesItsTrackToTheNextWriter) {
  Fixture f;
  for (std::uint64_t n = 0; n < 10; ++n, f.advance(kPeriodNs)) f.sample(1, n);
  f.core.on_writers_gone(1, 1, f.clock.now);
  EXPECT_EQ(f.core.active_tracks(), 1U) << "a real-time track coasts on its deadlines";
  f.sample(1, 10, std::nullopt, /*writer=*/2);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 11U) << "the next writer's sample takes it";
  f.advance(kPeriodNs);
  f.sample(1, 11, std::nullopt, /*writer=*/3);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kForeignWriter) << "and owns it";
}

TEST(TrackerCore, ADisposeOfAnAircraftWithoutATrackRetiresNoTrack) {
  Fixture f;
  f.core.on_retire(5, 1, f.clock.now);
  EXPECT_EQ(f.core.totals().retired, 0U);
  f.sample(5, 0);
  f.core.on_retire(5, 1, f.clock.now);
  EXPECT_EQ(f.core.totals().retired, 1U);
}

TEST(TrackerCore, ARepeatedDisposeAfterTheNextPlanTakesNeitherThePlanNorTheNextTrack) {
  // One approach ends (its dispose retires the track); the next approach's
  // plan comes; then a second dispose of the ended instance (DDS may deliver
  // one late). The next approach's first sample starts its track, on its plan.
  Fixture f;
  f.core.on_plan(hold_plan(3));
  f.sample(3, 0);
  f.core.on_retire(3, /*writer=*/1, f.clock.now);
  EXPECT_EQ(f.core.totals().retired, 1U);
  f.core.on_plan(hold_plan(3));
  f.core.on_retire(3, /*writer=*/1, f.clock.now);
  f.sample(3, 0, std::nullopt, /*writer=*/2);
  EXPECT_EQ(f.last_fate_of(3), SampleFate::kUsed);
  EXPECT_EQ(f.core.active_tracks(), 1U);
  EXPECT_EQ(f.ledger(3)->plan_revision.load(), hold_plan(3).revision) << "the new plan stays";
  EXPECT_EQ(f.core.totals().retired, 1U);
}

TEST(TrackerCore, ADisposeOfAnAircraftNobodyTracksRefusesNothing) {
  Fixture f;
  f.core.on_plan(hold_plan(7));
  f.core.on_retire(7, /*writer=*/9, f.clock.now);
  f.sample(7, 0);
  EXPECT_EQ(f.last_fate_of(7), SampleFate::kUsed);
  EXPECT_NE(f.ledger(7)->plan_revision.load(), 0U) << "the plan stays";
}

TEST(TrackerCore, ARetirementHoldsWhileSamplesKeepComing) {
  Fixture f;
  f.sample(3, 0);
  f.core.on_retire(3, 1, f.clock.now);
  // Samples every period for twice expire_after_s: each refused as retired.
  const auto periods = static_cast<std::uint64_t>(2.0 * f.config.track.expire_after_s / 0.05);
  for (std::uint64_t n = 1; n <= periods; ++n) {
    f.advance(kPeriodNs);
    f.sample(3, n);
  }
  EXPECT_EQ(f.core.active_tracks(), 0U);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kRetired), periods);
}

TEST(TrackerCoreFeed, AFutureStampIsRefused) {
  Fixture f;
  f.sample(1, 0, std::nullopt, 1, /*age_ns=*/-1'000'000'000);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kFuture), 1U);
  f.sample(1, 1, std::nullopt, 1, /*age_ns=*/-20'000'000);  // 20 ms of clock offset: allowed
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 1U);
}

TEST(TrackerCoreFeed, ExpiredLedgersAreReclaimedAndTheirCountsKept) {
  Fixture f;
  for (std::uint32_t id = 1; id <= kMaxLedgers; ++id) {
    f.sample(id, 0);
    if (id % kMaxAircraft == 0) {  // the track table holds 64: let them expire in batches
      f.advance(to_ns(f.config.track.expire_after_s) + kPeriodNs);
      f.core.coast_due(f.clock.now);
    }
  }
  f.advance(to_ns(f.config.track.expire_after_s) + kPeriodNs);
  f.core.coast_due(f.clock.now);
  EXPECT_EQ(f.core.active_tracks(), 0U);
  f.sample(5000, 0);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kTableFull), 0U) << "a new aircraft after every track expired";
  EXPECT_EQ(f.core.active_tracks(), 1U);
  EXPECT_EQ(f.core.totals().ledgers_reclaimed, 1U);
  EXPECT_EQ(f.core.reclaimed().snapshot().received, 1U);
  const auto t = f.core.totals();
  EXPECT_EQ(t.samples.received, kMaxLedgers + 1) << "no count lost with the reclaimed ledger";
  EXPECT_TRUE(t.samples.balanced());
}

TEST(TrackerCoreFeed, AQueuedCommandCountsInItsLedgerBeforeTheLedgerIsReclaimed) {
  // One ledger, the sends deferred and never released by hand: aircraft 1's
  // last coasting commands are still queued when aircraft 2 reclaims its ledger.
  CoreConfig c;
  c.tables.max_aircraft = 1;
  c.tables.max_ledgers = 1;
  Fixture f(c, SendTiming::kDeferred);
  f.sample(1, 0);
  f.advance(to_ns(f.config.track.expire_after_s) + kPeriodNs);
  f.core.coast_due(f.clock.now);
  f.sample(2, 0);
  f.core.send_queued();
  ASSERT_EQ(f.core.totals().ledgers_reclaimed, 1U);
  const auto sent_to = [&](std::uint32_t id) {
    return static_cast<std::uint64_t>(
        std::count_if(f.sink.sent.begin(), f.sink.sent.end(), [&](const Command& k) { return k.aircraft_id == id; }));
  };
  EXPECT_GT(sent_to(1), 1U);
  EXPECT_EQ(f.core.reclaimed().commands.load(), sent_to(1)) << "aircraft 1's commands, in the reclaimed ledger";
  EXPECT_EQ(f.ledger(2)->commands.load(), sent_to(2)) << "aircraft 2's ledger counts its own commands only";
}

TEST(TrackerCoreFeed, APlanWithAnOlderRevisionIsRefused) {
  Fixture f;
  auto p = hold_plan(1, 100.0);
  p.revision = 5;
  f.core.on_plan(p);
  p.revision = 4;
  p.reference.start_m = -50.0;
  f.core.on_plan(p);
  EXPECT_EQ(f.core.totals().plans_rejected, 1U);
  bool logged = false;
  for (const auto& e : f.events())
    logged |= e.kind == Event::Kind::kPlanRejected && std::strstr(e.text.data(), "below the stored revision 5");
  EXPECT_TRUE(logged);
  f.sample(1, 0);
  EXPECT_DOUBLE_EQ(f.sink.sent.back().reference_m, 100.0);
}

TEST(TrackerCoreFeed, AFullPlanTableMakesRoomForARealPlan) {
  Fixture f;
  for (std::uint32_t id = 1000; id < 1000 + kMaxAircraft; ++id, f.advance(1)) f.core.on_plan(hold_plan(id));
  f.core.on_plan(hold_plan(1, 80.0));  // a real aircraft's plan
  EXPECT_EQ(f.core.totals().plans_rejected, 0U);
  EXPECT_EQ(f.core.totals().plans_replaced, 1U);
  f.sample(1, 0);
  EXPECT_DOUBLE_EQ(f.sink.sent.back().reference_m, 80.0);
  // Plans of tracked aircraft are never replaced: with every plan tracked, a new one is refused.
  Fixture g;
  for (std::uint32_t id = 1; id <= kMaxAircraft; ++id) {
    g.core.on_plan(hold_plan(id));
    g.sample(id, 0);
  }
  g.core.on_plan(hold_plan(500));
  EXPECT_EQ(g.core.totals().plans_rejected, 1U);
  EXPECT_EQ(g.core.totals().plans_replaced, 0U);
}

TEST(TrackerCoreFeed, ARetirementLapsesAfterSilence) {
  Fixture f;
  f.sample(3, 0);
  f.core.on_retire(3, 1, f.clock.now);
  f.advance(kPeriodNs);
  f.sample(3, 1);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kRetired), 1U);
  f.advance(to_ns(f.config.track.expire_after_s));
  f.sample(3, 500);  // a new approach of the same aircraft
  EXPECT_EQ(f.core.active_tracks(), 1U);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 2U);
}


// The lateral axis's core is a TrackerCore with the lateral track's
// parameters: every rule of the pitch axis's, the deviation bounded by
// validation.max_lateral_m, the course as its reference, wings level when lost.
TEST(TrackerCoreLateral, TheLateralAxisHasThePitchAxissRules) {
  CoreConfig c = small_tables();
  c.lost_policy = "wave-off";
  Fixture f(c, SendTiming::kInTick, Axis::kLateral);
  f.core.on_plan(lateral_plan_of(hold_plan(1, 100.0)));
  f.core.on_plan(lateral_plan_of(hold_plan(2, 100.0)));
  // Aircraft 2 right of the course and holding: the command banks left, towards it.
  for (std::uint64_t n = 0; n < 10; ++n) f.sample(2, n, 10.0 + 0.01 * static_cast<double>(n % 3));
  ASSERT_EQ(f.sink.sent.size(), 10U);
  EXPECT_EQ(f.sink.sent.back().reference_m, 0.0) << "the course, not the pitch plan's 100 m";
  EXPECT_LT(f.sink.sent.back().pitch_cmd_rad, 0.0) << "right of the course: bank left";
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kTracking);
  f.core.on_retire(2, 1, f.clock.now);
  // Aircraft 1 on the centreline with a noise-free radar: exactly 0 every
  // time, all used (no frozen check).
  for (std::uint64_t n = 0; n < 20; ++n, f.advance(kPeriodNs)) f.sample(1, n, 0.0);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kFrozen), 0U);
  f.sample(1, 20, std::nan(""));
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kNonFinite) << "a non-finite lateral deviation is refused";
  f.sample(1, 21, std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kNonFinite);
  f.sample(1, 22, 2500.0);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kOutOfRange) << "beyond validation.max_lateral_m (2000 m)";
  f.sample(1, 23, -2500.0);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kOutOfRange);
  f.sample(1, 24, 0.0, /*writer=*/2);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kForeignWriter) << "one writer owns the aircraft's lateral instance";
  f.sample(1, 1ULL << 62);
  EXPECT_EQ(f.last_fate_of(1), SampleFate::kSequenceJump);
  const auto t = f.core.totals();
  EXPECT_EQ(t.samples.received, 36U);
  EXPECT_EQ(t.samples.of(SampleFate::kUsed), 30U);
  EXPECT_TRUE(t.samples.balanced());
  // Silent: coasting, then lost, whose command is wings level.
  for (int k = 0; k < 40; ++k) {
    f.advance(kPeriodNs);
    f.core.coast_due(f.clock.now);
  }
  ASSERT_EQ(f.ledger(1)->state.load(), static_cast<int>(TrackState::kLost));
  EXPECT_EQ(f.sink.sent.back().state, TrackState::kLost);
  EXPECT_EQ(f.sink.sent.back().pitch_cmd_rad, 0.0) << "the lateral wave-off is wings level";
}

TEST(IdIndex, AgreesWithAMapUnderRandomInsertsAndErases) {
  IdIndex index(500, 12345);
  std::map<std::uint32_t, std::uint32_t> reference;
  std::mt19937 rng(7);  // 32-bit draws
  // Ids from a small range (many collisions and runs) and from anywhere.
  for (int op = 0; op < 200000; ++op) {
    const auto id = static_cast<std::uint32_t>(op % 3 == 0 ? rng() : rng() % 2000);
    if (rng() % 3 == 0) {
      index.erase(id);
      reference.erase(id);
    } else if (reference.size() < 500 || reference.count(id) != 0) {
      const auto v = static_cast<std::uint32_t>(rng() % 100000);
      ASSERT_TRUE(index.insert(id, v));
      reference[id] = v;
    } else {
      ASSERT_FALSE(index.insert(id, 1)) << "full at its capacity";
    }
    ASSERT_EQ(index.size(), reference.size());
    if (op % 1000 == 0)
      for (std::uint32_t k = 0; k < 2000; ++k) {
        const auto it = reference.find(k);
        ASSERT_EQ(index.find(k), it == reference.end() ? IdIndex::kNone : it->second) << "id " << k;
      }
  }
}

TEST(DeadlineHeap, GivesTheEarliestUnderRandomUpdatesAndRemovals) {
  DeadlineHeap heap(300);
  std::map<std::uint32_t, std::int64_t> reference;
  std::mt19937 rng(11);
  for (int op = 0; op < 100000; ++op) {
    const auto slot = static_cast<std::uint32_t>(rng() % 300);
    if (rng() % 4 == 0) {
      heap.remove(slot);
      reference.erase(slot);
    } else {
      const std::int64_t t = static_cast<std::int64_t>(rng() % 1000);  // many ties
      heap.set(slot, t);
      reference[slot] = t;
    }
    ASSERT_EQ(heap.size(), reference.size());
    if (reference.empty()) continue;
    // The earliest, ties to the lower slot.
    auto best = reference.begin();
    for (auto it = reference.begin(); it != reference.end(); ++it)
      if (it->second < best->second) best = it;
    ASSERT_EQ(heap.top(), best->first);
    ASSERT_EQ(heap.top_ns(), best->second);
  }
}

TEST(TrackerCore, AThousandAircraftAreEachAnsweredAndCoastedOnTheirOwnDeadlines) {
  Fixture f(CoreConfig{});  // the default tables
  ASSERT_GE(f.core.max_aircraft(), 1000U);
  constexpr std::uint32_t kN = 1000;
  // Aircraft k's samples arrive k·50 µs into each period, as a scanning radar's.
  const std::int64_t spacing = kPeriodNs / kN;
  const std::int64_t t0 = f.clock.now;
  for (std::uint64_t n = 0; n < 3; ++n)
    for (std::uint32_t k = 0; k < kN; ++k) {
      f.clock.now = t0 + static_cast<std::int64_t>(n) * kPeriodNs + k * spacing;
      f.core.coast_due(f.clock.now);
      f.sample(100 + k, n);
    }
  EXPECT_EQ(f.core.active_tracks(), kN);
  EXPECT_EQ(f.sink.sent.size(), 3U * kN) << "every sample answered";
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kUsed), 3U * kN);
  EXPECT_EQ(f.core.totals().deadline_misses, 0U);
  // The radar stops: the next wake-up is the first aircraft's deadline, and
  // the tracks coast in the order their samples came.
  const std::int64_t first_deadline =
      t0 + 2 * kPeriodNs + to_ns(f.config.loop.params.ground.dt_s + f.config.timing.coast_margin_s);
  EXPECT_EQ(f.core.next_wake_ns(f.clock.now, to_ns(1.0)), first_deadline);
  f.sink.sent.clear();
  f.clock.now = first_deadline + 499 * spacing;
  f.core.coast_due(f.clock.now);
  ASSERT_EQ(f.sink.sent.size(), 500U) << "the first 500 deadlines have passed, not the rest";
  for (std::uint32_t k = 0; k < 500; ++k) {
    EXPECT_EQ(f.sink.sent[k].aircraft_id, 100 + k);
    EXPECT_EQ(f.sink.sent[k].state, TrackState::kCoasting);
  }
  EXPECT_EQ(f.core.next_wake_ns(f.clock.now, to_ns(1.0)), first_deadline + 500 * spacing);
  // Silence past expiry drops every track, and the tables are free again.
  f.clock.now += to_ns(f.config.track.expire_after_s) + kPeriodNs;
  f.core.coast_due(f.clock.now);
  EXPECT_EQ(f.core.active_tracks(), 0U);
  EXPECT_EQ(f.core.totals().dropped, kN);
  for (std::uint32_t k = 0; k < kN; ++k) f.sample(5000 + k, 0);
  EXPECT_EQ(f.core.active_tracks(), kN);
  EXPECT_EQ(f.core.totals().samples.of(SampleFate::kTableFull), 0U);
  EXPECT_TRUE(f.core.totals().samples.balanced());
}

}  // namespace
}  // namespace als::tracker

namespace als::tracker {
namespace {

TEST(LoopStages, KeepsEachStageApartInBothHistograms) {
  LoopStages stages;
  for (int i = 1; i <= 100; ++i) {
    stages.record(LoopStages::kDelivery, 1'000'000);  // 1 ms
    stages.record(LoopStages::kTake, 1'000);
    stages.record(LoopStages::kWrite, 50'000);
    stages.record(LoopStages::kTick, i * 1'000);
  }
  EXPECT_NEAR(stages.lifetime(LoopStages::kDelivery).percentiles().p50_ns, 1e6, 2e4);
  EXPECT_NEAR(stages.lifetime(LoopStages::kTake).percentiles().max_ns, 1e3, 20);
  EXPECT_NEAR(stages.lifetime(LoopStages::kTick).percentiles().p99_ns, 99e3, 2e3);
  EXPECT_EQ(stages.lifetime(LoopStages::kWrite).count(), 100u);
  const auto write = stages.buckets(LoopStages::kWrite).snapshot();
  EXPECT_EQ(write.count, 100u);
  EXPECT_NEAR(write.sum_s, 100 * 50e-6, 1e-9);
  // 50 µs falls in the le=5e-05 bucket, not in the one below it.
  EXPECT_EQ(write.cumulative[1], 0u);
  EXPECT_EQ(write.cumulative[2], 100u);
  EXPECT_EQ(stages.buckets(LoopStages::kDelivery).snapshot().bounds_s.front(), 50e-6) << "a latency's buckets";
}

}  // namespace
}  // namespace als::tracker
