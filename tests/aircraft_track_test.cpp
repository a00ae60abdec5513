// The track state machine, the sample checks and their accounting, the gate,
// and the lost policies.

#include "als/loop/aircraft_track.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

RadarMeasurement at(std::uint64_t seq, double altitude_m) { return RadarMeasurement{seq, altitude_m, 1000.0, 0.01}; }

// A track on a steady aircraft at 100 m with a small wobble (never frozen).
struct Fixture {
  AircraftTrack track;
  SampleLedger ledger;
  explicit Fixture(AircraftTrack::Params p = {}) : track(p) {}
  SampleFate feed(const RadarMeasurement& m, AircraftTrack::Output* out = nullptr) {
    SampleFate f = check_measurement(m, track.params().validation);
    if (f == SampleFate::kUsed) f = track.on_sample(m, out);
    ledger.count(f);
    return f;
  }
  static double wobble(std::uint64_t n) { return 100.0 + 0.01 * std::sin(0.7 * static_cast<double>(n)); }
  void fly(std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t n = from; n < to; ++n) EXPECT_EQ(feed(at(n, wobble(n))), SampleFate::kUsed) << n;
  }
};

TEST(AircraftTrack, AcquiresThenTracks) {
  Fixture f;
  f.track.start(at(0, 100.0));
  AircraftTrack::Output o;
  for (std::uint64_t n = 0; n < 5; ++n) {
    ASSERT_EQ(f.feed(at(n, Fixture::wobble(n)), &o), SampleFate::kUsed);
    EXPECT_EQ(o.state, TrackState::kAcquiring) << n;
  }
  ASSERT_EQ(f.feed(at(5, Fixture::wobble(5)), &o), SampleFate::kUsed);
  EXPECT_EQ(o.state, TrackState::kTracking);
  EXPECT_EQ(o.answers_seq, 5U);
  EXPECT_EQ(f.track.status().transitions, 1U);
}

TEST(AircraftTrack, RejectsEachBadSampleByReasonAndAccountsForAll) {
  Fixture f;
  f.track.start(at(0, 100.0));
  f.fly(0, 20);
  const auto before = f.track.controller().state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.feed(at(20, nan)), SampleFate::kNonFinite);
  EXPECT_EQ(f.feed({20, 100.0, std::numeric_limits<double>::infinity(), 0.0}), SampleFate::kNonFinite);
  EXPECT_EQ(f.feed(at(20, 1e6)), SampleFate::kOutOfRange);
  EXPECT_EQ(f.feed({20, 100.0, -1.0, 0.0}), SampleFate::kOutOfRange);
  EXPECT_EQ(f.feed({20, 100.0, 1000.0, 3.0}), SampleFate::kStale);
  EXPECT_EQ(f.feed(at(19, 100.0)), SampleFate::kDuplicate);
  EXPECT_EQ(f.feed(at(12, 100.0)), SampleFate::kOldSequence);
  EXPECT_EQ(f.feed(at(20, 160.0)), SampleFate::kOutlier);
  // None of them reached a filter.
  EXPECT_EQ(f.track.controller().state(), before);
  EXPECT_EQ(f.ledger.received, 28U);
  EXPECT_EQ(f.ledger.of(SampleFate::kUsed), 20U);
  EXPECT_EQ(f.ledger.rejected(), 8U);
  EXPECT_TRUE(f.ledger.balanced());
}

TEST(AircraftTrack, ASampleWhoseSlotWasCoastedIsSupersededAndGapsAreCoastedThrough) {
  Fixture f;
  f.track.start(at(0, 100.0));
  f.fly(0, 10);
  const auto o = f.track.coast();  // slot 10: its sample was late
  EXPECT_EQ(o.state, TrackState::kCoasting);
  EXPECT_EQ(o.slot, 10U);
  EXPECT_EQ(f.feed(at(10, Fixture::wobble(10))), SampleFate::kSuperseded);
  AircraftTrack::Output u;
  // 11 and 12 never came: 13 is used after coasting through 11 and 12.
  ASSERT_EQ(f.feed(at(13, Fixture::wobble(13)), &u), SampleFate::kUsed);
  EXPECT_EQ(u.slot, 13U);
  EXPECT_EQ(u.state, TrackState::kTracking);
  EXPECT_EQ(f.track.status().slot, 13U);
  EXPECT_TRUE(f.ledger.balanced());
}

TEST(AircraftTrack, FrozenValuesAreRefusedFromTheNthRepeat) {
  AircraftTrack::Params p;
  p.frozen_after = 3;
  Fixture f(p);
  f.track.start(at(0, 100.0));
  f.fly(0, 10);
  EXPECT_EQ(f.feed(at(10, 100.5)), SampleFate::kUsed);
  EXPECT_EQ(f.feed(at(11, 100.5)), SampleFate::kUsed);
  EXPECT_EQ(f.feed(at(12, 100.5)), SampleFate::kFrozen);
  EXPECT_EQ(f.feed(at(13, 100.5)), SampleFate::kFrozen);
  EXPECT_EQ(f.feed(at(14, 100.25)), SampleFate::kUsed);
}

TEST(AircraftTrack, CoastsThenGoesLostThenReacquires) {
  AircraftTrack::Params p;
  p.lost_after_s = 0.5;  // 10 slots of 0.05 s
  Fixture f(p);
  f.track.start(at(0, 100.0));
  f.fly(0, 20);
  for (int k = 1; k < 10; ++k) EXPECT_EQ(f.track.coast().state, TrackState::kCoasting) << k;
  EXPECT_EQ(f.track.coast().state, TrackState::kLost);
  EXPECT_EQ(f.track.status().state, TrackState::kLost);
  // The radar restarted: seq from 0 again. Lost accepts it and re-acquires.
  AircraftTrack::Output o;
  ASSERT_EQ(f.feed(at(0, 105.0), &o), SampleFate::kUsed);
  EXPECT_EQ(o.state, TrackState::kAcquiring);
  EXPECT_EQ(f.track.status().reacquisitions, 1U);
  EXPECT_EQ(f.track.controller().noise_filter().state().filter[0], 105.0);
}

TEST(AircraftTrack, ALostTrackGatesTheSampleThatWouldReacquireIt) {
  AircraftTrack::Params p;
  p.lost_after_s = 0.5;  // 10 slots
  Fixture f(p);
  f.track.start(at(0, 100.0));
  f.fly(0, 20);
  for (int k = 0; k < 10; ++k) f.track.coast();
  ASSERT_EQ(f.track.status().state, TrackState::kLost);
  // 10 slots since the last used sample at ~100 m: the aircraft can be
  // within 20 m/s × 0.55 s = 11 m plus the gate (5.33 m) of it.
  const double reach = f.track.gate_m(0) + p.max_vertical_speed_m_s * 11 * 0.05;
  EXPECT_NEAR(reach, 16.3, 0.05);
  EXPECT_EQ(f.feed(at(30, 100.0 + reach + 1.0)), SampleFate::kOutlier);
  EXPECT_EQ(f.feed(at(31, 100.0 - reach - 1.0)), SampleFate::kOutlier);
  EXPECT_EQ(f.track.status().state, TrackState::kLost);
  EXPECT_EQ(f.track.status().reacquisitions, 0U);
  AircraftTrack::Output o;
  EXPECT_EQ(f.feed(at(32, 100.0 + reach - 1.0), &o), SampleFate::kUsed);
  EXPECT_EQ(o.state, TrackState::kAcquiring);
  EXPECT_EQ(f.track.status().reacquisitions, 1U);

  // A run of outlier_reacquire_after far samples is the aircraft: followed.
  Fixture g(p);
  g.track.start(at(0, 100.0));
  g.fly(0, 20);
  for (int k = 0; k < 10; ++k) g.track.coast();
  for (std::uint64_t n = 40; n < 44; ++n) EXPECT_EQ(g.feed(at(n, 400.0 + 0.1 * static_cast<double>(n))), SampleFate::kOutlier);
  EXPECT_EQ(g.feed(at(44, 404.4), &o), SampleFate::kUsed);
  EXPECT_EQ(o.state, TrackState::kAcquiring);
  EXPECT_EQ(g.track.controller().noise_filter().state().filter[0], 404.4);
  EXPECT_TRUE(g.ledger.balanced());
  EXPECT_EQ(g.ledger.of(SampleFate::kOutlier), 4U);
}

TEST(AircraftTrack, LostPoliciesHoldDecayingOrWaveOff) {
  for (auto policy : {AircraftTrack::LostPolicy::kHoldDecaying, AircraftTrack::LostPolicy::kWaveOff}) {
    AircraftTrack::Params p;
    p.lost_after_s = 0.1;
    p.lost_policy = policy;
    p.hold_decay_tau_s = 1.0;
    Fixture f(p);
    f.track.start(at(0, 100.0));
    // A reference 5 m above: the controller commands nose up.
    Reference r;
    r.start_m = 105.0;
    f.track.set_plan(r, 0);
    f.fly(0, 10);
    f.track.coast();
    const auto first = f.track.coast();  // 2 slots = 0.1 s: lost
    ASSERT_EQ(first.state, TrackState::kLost);
    AircraftTrack::Output later{};
    for (int k = 0; k < 20; ++k) later = f.track.coast();  // 1 s later
    if (policy == AircraftTrack::LostPolicy::kWaveOff) {
      EXPECT_EQ(first.command.pitch_cmd_rad, p.wave_off_pitch_rad);
      EXPECT_EQ(later.command.pitch_cmd_rad, p.wave_off_pitch_rad);
    } else {
      ASSERT_NE(first.command.pitch_cmd_rad, 0.0);
      EXPECT_NEAR(later.command.pitch_cmd_rad / first.command.pitch_cmd_rad, std::exp(-20 * 0.05), 1e-12);
    }
  }
}

TEST(AircraftTrack, WhileAcquiringASampleIsGatedAgainstThePreviousOne) {
  Fixture f;
  f.track.start(at(0, 100.0));
  f.fly(0, 2);
  EXPECT_EQ(f.feed(at(2, 130.0)), SampleFate::kOutlier);  // 30 m in one slot: beyond 20 m/s
  EXPECT_EQ(f.track.status().state, TrackState::kAcquiring);
  EXPECT_EQ(f.feed(at(3, 100.9)), SampleFate::kUsed);     // 0.9 m in two slots: within
}

TEST(AircraftTrack, ARunOfOutliersIsTheAircraftAndIsFollowed) {
  Fixture f;
  f.track.start(at(0, 100.0));
  f.fly(0, 20);
  for (std::uint64_t n = 20; n < 24; ++n) EXPECT_EQ(f.feed(at(n, 150.0 + 0.1 * static_cast<double>(n))), SampleFate::kOutlier);
  AircraftTrack::Output o;
  EXPECT_EQ(f.feed(at(24, 152.4), &o), SampleFate::kUsed);  // the fifth in a row
  EXPECT_EQ(o.state, TrackState::kAcquiring);
  EXPECT_EQ(f.track.status().reacquisitions, 1U);
}

TEST(AircraftTrack, TheGateFollowsARampAndAStepWithoutRejecting) {
  // A glide (ramp) and a step reference, flown by the loop's own aircraft
  // would be better; here the "aircraft" follows the reference exactly,
  // which a gate built on the wrong prediction would reject at the step.
  for (auto kind : {Reference::Kind::kRamp, Reference::Kind::kStep}) {
    Fixture f;
    Reference r;
    r.kind = kind;
    r.start_m = 100.0;
    r.start_time_s = 1.0;
    r.step_height_m = 3.0;
    r.ramp_rate_m_s = -3.0;
    f.track.start(at(0, 100.0));
    f.track.set_plan(r, 0);
    for (std::uint64_t n = 0; n < 200; ++n) {
      const double t = static_cast<double>(n) * 0.05;
      const double alt = kind == Reference::Kind::kRamp ? r.at(t) : 100.0 + 3.0 * (1.0 - std::exp(-std::max(0.0, t - 1.0)));
      ASSERT_EQ(f.feed(at(n, alt + 0.001 * std::sin(static_cast<double>(n)))), SampleFate::kUsed) << n;
    }
  }
}

TEST(AircraftTrack, ANewPlanOrAStepsJumpNeverMakesAGenuineSampleAnOutlier) {
  // A steady aircraft at 100 m, tracked; then plans that move the reference
  // by 20 m and 240 m at once, and a glide. The aircraft has not moved: every
  // sample is used (the control filter's transient is not the aircraft's).
  Fixture f;
  Reference hold;
  hold.kind = Reference::Kind::kHold;
  hold.start_m = 100.0;
  f.track.start(at(0, 100.0));
  f.track.set_plan(hold, 0);
  std::uint64_t n = 0;
  const auto fly = [&](int samples) {
    for (int k = 0; k < samples; ++k, ++n)
      ASSERT_EQ(f.feed(at(n, 100.0 + 0.001 * std::sin(static_cast<double>(n)))), SampleFate::kUsed) << n;
  };
  fly(40);
  Reference step = hold;
  step.kind = Reference::Kind::kStep;
  step.start_time_s = 0.0;
  step.step_height_m = 20.0;
  f.track.set_plan(step, static_cast<std::int64_t>(n));
  fly(40);
  hold.start_m = 340.0;
  f.track.set_plan(hold, static_cast<std::int64_t>(n));
  fly(40);
  Reference glide;
  glide.kind = Reference::Kind::kRamp;
  glide.start_m = 100.0;
  glide.ramp_rate_m_s = -3.0;
  glide.ramp_clamped = true;
  glide.ramp_end_m = 15.0;
  f.track.set_plan(glide, static_cast<std::int64_t>(n));
  fly(40);
  EXPECT_EQ(f.track.status().state, TrackState::kTracking);
}

TEST(AircraftTrack, TheGateIsTheDerivedOne) {
  AircraftTrack::Params p;
  AircraftTrack t(p);
  const double s = p.gate_sigmas * p.radar_sigma_m / std::sqrt(1.0 - p.control.tracker.alpha);
  EXPECT_NEAR(t.gate_m(0), s + 0.5 * 5.0 * 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(t.gate_m(19), s + 0.5 * 5.0 * 1.0, 1e-12);
}

TEST(AircraftTrack, ParamsNameTheBadField) {
  AircraftTrack::Params p;
  p.frozen_after = 1;
  try {
    AircraftTrack t(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "frozen_after");
  }
  p = {};
  p.expire_after_s = 0.5;  // not after lost_after_s = 1
  EXPECT_THROW(AircraftTrack{p}, ParameterError);
}

}  // namespace
}  // namespace als
