// The approach: the flare and touchdown against their closed forms, the
// wave-off window and the tilt as ACLS has them, the campaign the same for
// any thread count and with or without lanes, and its configuration.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "als/analysis/montecarlo.hpp"
#include "als/approach/approach_flight.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/random.hpp"
#include "als/config/approach_config.hpp"

namespace als {
namespace {

// The guidance on a runway at a constant ground speed V, with the range
// filter started at V: the reference the ground would have a perfect
// aircraft fly.
struct PerfectRunway {
  double v_m_s{70.0};
  ApproachGuidance::Params params = [this] {
    ApproachGuidance::Params p;
    p.nominal_ground_speed_m_s = v_m_s;
    p.intercept_altitude_m = 0.0;
    return p;
  }();
  ApproachGuidance guidance{params};
  ApproachGeometry geometry{params.geometry};
};

TEST(Flare, APerfectAircraftTouchesDownAtTheDesignedSinkRate) {
  PerfectRunway w;
  const double dt = w.params.dt_s, tan_g = w.geometry.tan_glide_slope();
  const double h_f = w.params.geometry.flare_height_m, v_td = w.params.geometry.touchdown_sink_rate_m_s;
  double d = 3000.0, prev_r = 0.0, prev_rate = 0.0;
  bool was_flaring = false;
  for (std::uint64_t n = 0; n < 100000; ++n) {
    const auto g = w.guidance.reference(w.geometry.range_m(d), static_cast<double>(n) * dt, 0.0, 0.0);
    if (!was_flaring && w.guidance.state().flaring) {
      // The flare leaves the glide slope without a step or a kink.
      EXPECT_NEAR(g.reference_rate_m_s, -w.v_m_s * tan_g, 0.2) << "ḣ at entry";
      EXPECT_NEAR(prev_rate, -w.v_m_s * tan_g, 1e-9);
      EXPECT_NEAR(g.reference_m, prev_r + prev_rate * dt, 1e-3 * h_f);
      EXPECT_NEAR(w.guidance.state().flare_height_m, h_f, 1e-12);
      EXPECT_NEAR(w.guidance.state().flare_tau_s, h_f / (w.v_m_s * tan_g - v_td), 1e-9);
      was_flaring = true;
    }
    if (was_flaring && g.reference_m <= 0.0) {
      // Touchdown: the crossing of r = 0 between two samples; ḣ = −(h + h0)/τ there is −v_td.
      const double f = prev_r / (prev_r - g.reference_m);
      const double rate_at_touchdown = prev_rate + f * (g.reference_rate_m_s - prev_rate);
      EXPECT_NEAR(-rate_at_touchdown, v_td, 1e-3 * v_td);
      EXPECT_NEAR(-(g.reference_m - prev_r) / dt, v_td, 0.01 * v_td) << "the sampled path sinks at v_td too";
      const double tau = w.guidance.state().flare_tau_s;
      const double h0 = v_td * tau;
      // Closed form: the flare lasts τ ln((h_f + h0)/h0).
      const double t_touch = static_cast<double>(n - 1) * dt + f * dt;
      EXPECT_NEAR(t_touch - w.guidance.state().flare_start_s, tau * std::log((h_f + h0) / h0), 1e-3);
      return;
    }
    prev_r = g.reference_m;
    prev_rate = g.reference_rate_m_s;
    d -= w.v_m_s * dt;
  }
  FAIL() << "the reference never reached the runway";
}

TEST(Flare, AFlareByTimeStartsThatLongBeforeTheGlideSlopesTouchdown) {
  ApproachGeometryParams p;
  p.flare_time_s = 5.0;
  const ApproachGeometry g(p);
  EXPECT_NEAR(g.flare_height_m(60.0), 60.0 * g.tan_glide_slope() * 5.0, 1e-12);
  p.profile = ApproachProfile::kCarrier;
  EXPECT_EQ(ApproachGeometry(p).flare_height_m(60.0), 0.0) << "no flare onto a deck";
}

TEST(Geometry, RangeAimPointAndWires) {
  const ApproachGeometry runway(ApproachGeometryParams::runway());
  EXPECT_DOUBLE_EQ(runway.to_aim_m(runway.range_m(1234.5)), 1234.5);
  EXPECT_DOUBLE_EQ(runway.touchdown_point_m(-100.0), 405.0) << "100 m past a 305 m aim point";
  EXPECT_NEAR(runway.glide_slope_m(1000.0), 1000.0 * std::tan(3.0 * std::numbers::pi / 180.0), 1e-12);
  const ApproachGeometry carrier(ApproachGeometryParams::carrier());
  EXPECT_DOUBLE_EQ(carrier.params().aim_point_m, 66.0) << "half a spacing before the 3-wire at 72 m";
  EXPECT_EQ(carrier.wire_caught(40.0), 1U);
  EXPECT_EQ(carrier.wire_caught(61.0), 3U);
  EXPECT_EQ(carrier.wire_caught(84.0), 4U);
  EXPECT_EQ(carrier.wire_caught(84.1), 0U) << "a bolter";
  EXPECT_EQ(carrier.wire_caught(-0.5), 0U) << "before the ramp: a ramp strike, no wire";
  EXPECT_NEAR(carrier.deck_m(2.25, 0.0), 1.0 * std::sin(2.0 * std::numbers::pi * 2.25 / 9.0), 1e-15);
}

TEST(Geometry, TheShipCarriesTheAngledDecksCentrelineAcrossTheApproach) {
  const ApproachGeometry runway(ApproachGeometryParams::runway());
  EXPECT_EQ(runway.centreline_m(60.0), 0.0) << "a runway does not move";
  auto p = ApproachGeometryParams::carrier();
  EXPECT_EQ(p.deck_angle_deg, 9.0);
  EXPECT_NEAR(p.ship_speed_m_s, 5.144, 1e-3) << "10 kt";
  const ApproachGeometry carrier(p);
  const double drift = p.ship_speed_m_s * std::sin(9.0 * std::numbers::pi / 180.0);  // 0.80 m/s to the right
  EXPECT_EQ(carrier.centreline_m(0.0), 0.0) << "the course at lock-on";
  EXPECT_NEAR(carrier.centreline_m(60.0), 60.0 * drift, 1e-12);
  p.deck_sway_amplitude_m = 1.5;
  p.deck_sway_period_s = 12.0;
  const ApproachGeometry swaying(p);
  EXPECT_NEAR(swaying.centreline_m(3.0), 3.0 * drift + 1.5, 1e-12) << "a quarter of the sway's period";
  // A geometry whose deck does not move keeps the digest it had before the moving deck's settings.
  auto still = ApproachGeometryParams::carrier();
  still.ship_speed_m_s = 0.0;
  auto also_still = still;
  also_still.deck_angle_deg = 20.0;
  EXPECT_EQ(geometry_digest(still), geometry_digest(also_still));
  EXPECT_NE(geometry_digest(still), geometry_digest(ApproachGeometryParams::carrier()));
}

TEST(ApproachFlight, OnACarrierBothAxesLandOnTheMovingCentreline) {
  LoopConfig loop;
  loop.finalize();
  ApproachConfig c = ApproachConfig::defaults("carrier");
  c.finalize(loop);
  auto f = c.flight(loop);
  f.turbulence_enabled = false;
  f.lateral = true;
  ApproachRun run;
  run.seed = 5;
  run.lateral_offset_m = 20.0;
  const auto o = fly_approach(f, run);
  ASSERT_TRUE(o.touched_down) << to_string(o.phase) << ", " << to_string(o.waveoff_reason);
  const ApproachGeometry g(f.guidance.geometry);
  // The centreline moved tens of metres right while the aircraft flew; it
  // touches down on it, not on the course it locked on to.
  EXPECT_GT(g.centreline_m(o.touchdown_time_s), 30.0);
  EXPECT_LT(std::abs(o.touchdown_lateral_m), 27.0 * 0.3048);
}

TEST(Geometry, ATouchdownBeforeTheRampOrThresholdIsNamedSo) {
  ApproachOutcome o;
  EXPECT_EQ(landing_of(o, ApproachProfile::kCarrier), "");
  o.touched_down = true;
  o.wire = 3;
  EXPECT_EQ(landing_of(o, ApproachProfile::kCarrier), "wire 3");
  o.wire = 0;
  EXPECT_EQ(landing_of(o, ApproachProfile::kCarrier), "bolter");
  EXPECT_EQ(landing_of(o, ApproachProfile::kRunway), "on the runway");
  o.undershoot = true;
  EXPECT_EQ(landing_of(o, ApproachProfile::kCarrier), "ramp strike");
  EXPECT_EQ(landing_of(o, ApproachProfile::kRunway), "short landing (before the threshold)");
}

// The guidance flown to a time to go with benign observations, then one
// observation out of limits.
ApproachPhase out_of_limits_at(double time_to_go_s, double error_m) {
  ApproachGuidance::Params p;
  p.nominal_ground_speed_m_s = 70.0;
  p.geometry.flare_height_m = 0.0;
  ApproachGuidance g(p);
  const ApproachGeometry geo(p.geometry);
  const double dt = p.dt_s;
  double d = 70.0 * 40.0;
  for (std::uint64_t n = 0;; ++n) {
    const auto ref = g.reference(geo.range_m(d), static_cast<double>(n) * dt, 0.0, 0.0);
    ApproachObservation o;
    o.tracking = o.coupled = o.flying_commands = true;
    o.error_rate_m_s = 0.0;
    const bool there = ref.time_to_go_s <= time_to_go_s;
    o.error_m = there ? error_m : 0.0;
    g.monitor(o);
    if (there) return g.phase();
    d -= 70.0 * dt;
  }
}

TEST(WaveOff, OnlyInsideTheWindowFrom12_5To1_5SecondsToGo) {
  EXPECT_EQ(out_of_limits_at(13.0, 10.0), ApproachPhase::kCommandControl) << "13 s out: too early";
  EXPECT_EQ(out_of_limits_at(10.0, 10.0), ApproachPhase::kWaveOff);
  EXPECT_EQ(out_of_limits_at(1.0, 10.0), ApproachPhase::kTenSecond) << "1 s out: committed";
  EXPECT_EQ(out_of_limits_at(10.0, 1.0), ApproachPhase::kTenSecond) << "within limits";
}

TEST(WaveOff, TheReasonIsNamedAndTheReferenceClimbsAway) {
  ApproachGuidance::Params p;
  p.nominal_ground_speed_m_s = 70.0;
  ApproachGuidance g(p);
  const ApproachGeometry geo(p.geometry);
  const double t_go = 8.0;
  g.reference(geo.range_m(70.0 * t_go), 50.0, 0.0, 0.0);
  ApproachObservation o;
  o.tracking = o.coupled = o.flying_commands = true;
  o.error_m = -5.0 - p.max_altitude_error_m;
  o.position_m = 40.0;
  EXPECT_TRUE(g.monitor(o));
  EXPECT_EQ(g.phase(), ApproachPhase::kWaveOff);
  EXPECT_EQ(g.state().waveoff_reason, WaveOffReason::kAltitudeHigh);
  EXPECT_NEAR(g.state().waveoff_time_to_go_s, t_go, 1e-9);
  const auto climb = g.reference(geo.range_m(70.0 * (t_go - 1.0)), 51.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(climb.reference_m, 40.0 + p.waveoff_climb_rate_m_s * 1.0);
  o.error_m = 0.0;
  o.on_ground = true;
  EXPECT_FALSE(g.monitor(o)) << "a wave-off is final";
}

TEST(WaveOff, SinkRateBeyondItsLimit) {
  ApproachGuidance::Params p;
  p.nominal_ground_speed_m_s = 70.0;
  ApproachGuidance g(p);
  const ApproachGeometry geo(p.geometry);
  const auto ref = g.reference(geo.range_m(70.0 * 6.0), 0.0, 0.0, 0.0);
  ApproachObservation o;
  o.tracking = o.coupled = o.flying_commands = true;
  // ż = ṙ − że: an error rate of +3 m/s on the glide slope's −3.7 m/s is −6.7 m/s.
  o.error_rate_m_s = p.max_sink_rate_m_s + ref.reference_rate_m_s + 0.5;
  g.monitor(o);
  EXPECT_EQ(g.state().waveoff_reason, WaveOffReason::kSinkRate);
}

TEST(WaveOff, TheLateralLimitJudgesTheLateralTrackWhenThereIsOne) {
  ApproachGuidance::Params p;
  p.nominal_ground_speed_m_s = 70.0;
  const ApproachGeometry geo(p.geometry);
  const auto at = [&](double t_go, bool known, double lateral_error_m) {
    ApproachGuidance g(p);
    g.reference(geo.range_m(70.0 * t_go), 0.0, 0.0, 0.0);
    ApproachObservation o;
    o.tracking = o.coupled = o.flying_commands = true;
    o.lateral_known = known;
    o.lateral_error_m = lateral_error_m;
    g.monitor(o);
    return g.state().waveoff_reason;
  };
  EXPECT_EQ(at(8.0, true, -(p.max_lateral_error_m + 0.5)), WaveOffReason::kLateral) << "right of the course";
  EXPECT_EQ(at(8.0, true, p.max_lateral_error_m + 0.5), WaveOffReason::kLateral) << "left of it";
  EXPECT_EQ(at(8.0, true, p.max_lateral_error_m - 0.5), WaveOffReason::kNone) << "inside the limit";
  EXPECT_EQ(at(8.0, false, 1e3), WaveOffReason::kNone) << "no lateral track: no lateral limit";
  EXPECT_EQ(at(13.0, true, 1e3), WaveOffReason::kNone) << "before the window";
  p.max_lateral_error_m = 0.0;
  EXPECT_EQ(at(8.0, true, 1e3), WaveOffReason::kNone) << "0: no lateral limit";
  EXPECT_EQ(to_string(WaveOffReason::kLateral), "lateral");
}

TEST(Coupler, CouplesOnRequestAndTiltsAfterTwoSecondsOfSilence) {
  AircraftCoupler a;
  EXPECT_EQ(a.command(0.0, 0.1, false), 0.0) << "not asked: flies level";
  EXPECT_FALSE(a.coupled());
  EXPECT_EQ(a.command(0.05, 0.2, true), 0.2);
  EXPECT_TRUE(a.coupled());
  EXPECT_FALSE(a.flying_commands()) << "the coupling command was made before the ground knew";
  a.command(0.10, 0.3, true);
  EXPECT_TRUE(a.flying_commands());
  a.tick(0.10 + 1.95);
  EXPECT_TRUE(a.coupled()) << "1.95 s of silence";
  a.tick(0.10 + 2.0);
  EXPECT_FALSE(a.coupled());
  EXPECT_EQ(a.state().reason, UncoupleReason::kTilt);
  EXPECT_EQ(a.state().tilts, 1U);
  EXPECT_EQ(a.flown_pitch_rad(), 0.3) << "holds the last command it flew";
  EXPECT_EQ(a.command(2.2, 0.4, true), 0.4) << "commands again: couples again";
  EXPECT_EQ(a.state().couples, 2U);
}

TEST(Coupler, TheBankIsFlownCoupledWithinThePhasesLimit) {
  AircraftCoupler a;
  const double capture = a.params().bank_limit_rad, final_limit = a.params().final_bank_limit_rad;
  EXPECT_NEAR(capture, 25.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(final_limit, 10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(a.bank(0.3, false), 0.0) << "uncoupled: wings level";
  a.command(0.0, 0.0, true);
  ASSERT_TRUE(a.coupled());
  EXPECT_EQ(a.bank(0.3, false), 0.3) << "inside the capture limit: as commanded";
  EXPECT_EQ(a.bank(0.6, false), capture);
  EXPECT_EQ(a.bank(-0.6, false), -capture);
  EXPECT_EQ(a.bank(0.3, true), final_limit) << "on final, tighter";
  EXPECT_EQ(a.bank(-0.1, true), -0.1);
  AircraftCouplerParams bad;
  bad.final_bank_limit_rad = bad.bank_limit_rad * 1.5;
  EXPECT_THROW(AircraftCoupler{bad}, ParameterError) << "a final limit wider than the capture's";
  // The aircraft's side of an approach: final from the ten-second phase's command on.
  ApproachAircraft ac(ApproachGeometry(ApproachGeometryParams{}), {}, 4200.0, 70.0, 0.0, 0);
  ac.command(0.0, 0.0, ApproachPhase::kCommandControl);
  EXPECT_EQ(ac.bank(0.3), 0.3);
  ac.command(0.05, 0.0, ApproachPhase::kTenSecond);
  EXPECT_EQ(ac.bank(0.3), final_limit);
}

TEST(Coupler, AnUncoupleReturnsToReadyOutsideTheWindowAndWavesOffInside) {
  for (const double t_go : {20.0, 8.0}) {
    ApproachGuidance::Params p;
    p.nominal_ground_speed_m_s = 70.0;
    ApproachGuidance g(p);
    const ApproachGeometry geo(p.geometry);
    ApproachObservation o;
    o.tracking = o.coupled = o.flying_commands = true;
    // Fly in from 30 s out, coupled, to t_go.
    const double dt = p.dt_s;
    std::uint64_t n = 0;
    for (double d = 70.0 * 30.0; d > 70.0 * t_go; d -= 70.0 * dt, ++n) {
      g.reference(geo.range_m(d), static_cast<double>(n) * dt, 0.0, 0.0);
      g.monitor(o);
      if (n == 3) {
        ASSERT_EQ(g.phase(), ApproachPhase::kCommandControl);
      }
    }
    g.reference(geo.range_m(70.0 * t_go), static_cast<double>(n) * dt, 0.0, 0.0);
    o.coupled = o.flying_commands = false;
    g.monitor(o);
    if (t_go > p.window_start_s) {
      EXPECT_EQ(g.phase(), ApproachPhase::kReady);
    } else {
      EXPECT_EQ(g.phase(), ApproachPhase::kWaveOff);
      EXPECT_EQ(g.state().waveoff_reason, WaveOffReason::kUncoupled);
    }
    EXPECT_EQ(g.state().uncouples, 1U);
  }
}

TEST(ApproachFlight, ANominalApproachGoesThroughEveryPhaseToTouchdown) {
  ApproachConfig c = ApproachConfig::defaults("runway");
  LoopConfig loop;
  loop.finalize();
  c.finalize(loop);
  auto f = c.flight(loop);
  f.turbulence_enabled = f.radar_noise_enabled = false;
  ApproachRun run;
  ApproachFlight flight(f, std::span<const ApproachRun>(&run, 1));
  ApproachPhase seen = ApproachPhase::kAcquired;
  std::uint64_t n = 0;
  for (; n < 5000 && !flight.guidance(0).finished(); ++n) {
    flight.step(n);
    const auto p = flight.guidance(0).phase();
    if (p != seen) {
      EXPECT_EQ(static_cast<int>(p), static_cast<int>(seen) + 1 + (p == ApproachPhase::kTouchdown ? 1 : 0))
          << to_string(seen) << " → " << to_string(p);
      seen = p;
    }
  }
  EXPECT_EQ(seen, ApproachPhase::kTouchdown);
  EXPECT_EQ(flight.guidance(0).state().transitions, 5U) << "acquired → ready → coupled → command → 10 s → touchdown";
  const auto o = fly_approach(f, run);
  EXPECT_TRUE(o.touched_down);
  EXPECT_GT(o.touchdown_point_m, c.campaign.short_limit_m);
  EXPECT_LT(o.touchdown_point_m, c.campaign.long_limit_m);
  EXPECT_GT(o.sink_rate_m_s, 0.0);
  EXPECT_LT(o.sink_rate_m_s, c.campaign.max_sink_rate_m_s);
}

// The 747 with its inner loops, the ground's gains scaled for it (K0 0.004),
// the coupler's 10 degrees, the campaign's headwind as the logarithmic W20.
LoopConfig b747_scaled_loop() {
  LoopConfig loop;
  loop.params.airframe.model = "b747-approach";
  loop.params.airframe.wind = "logarithmic";
  loop.params.ground.controller.k0_rad_per_m = 0.004;
  loop.params.ground.controller.limit_enabled = true;
  loop.params.ground.controller.limit_rad = 10.0 * std::numbers::pi / 180.0;
  loop.params.ground.controller.anti_windup = true;
  loop.finalize();
  return loop;
}

TEST(ApproachFlight, The747FliesItThroughItsAirAndLands) {
  // The 747 with its inner loops: the ground's gains scaled for it, the
  // coupler's 10 degrees, the campaign's headwind as the logarithmic W20,
  // the airframe models' flare (25 m, designed for 1.2 m/s).
  const LoopConfig loop = b747_scaled_loop();
  ApproachConfig c = ApproachConfig::defaults("runway");
  c.finalize(loop);
  EXPECT_EQ(c.guidance.geometry.flare_height_m, kAirframeFlareHeight_m) << "the airframe models' flare";
  EXPECT_EQ(c.guidance.geometry.touchdown_sink_rate_m_s, kAirframeFlareSinkRate_m_s);
  auto f = c.flight(loop);
  f.turbulence_enabled = false;  // the radar's noise only: every approach lands
  EXPECT_NEAR(f.airspeed_m_s, 67.36, 0.01) << "the data set's trim airspeed, not the profile's 70 m/s";
  ApproachRun calm, windy;
  windy.headwind_m_s = 8.0;
  windy.seed = calm.seed = 3;
  ApproachFlight a(f, std::span<const ApproachRun>(&calm, 1)), b(f, std::span<const ApproachRun>(&windy, 1));
  ASSERT_NE(a.airframe(), nullptr);
  // Lock-on at 4200 m, about 230 m up: the log law's wind there is above its W20.
  EXPECT_DOUBLE_EQ(a.approach_aircraft(0).ground_speed_m_s(), f.airspeed_m_s);
  EXPECT_GT(b.airframe()->headwind_m_s(), 8.0);
  EXPECT_DOUBLE_EQ(b.approach_aircraft(0).ground_speed_m_s(), f.airspeed_m_s - b.airframe()->headwind_m_s());
  EXPECT_DOUBLE_EQ(b.airframe()->airspeed_m_s(), f.airspeed_m_s) << "trimmed in the air mass";
  for (const auto& run : {calm, windy}) {
    const auto o = fly_approach(f, run);
    EXPECT_TRUE(o.touched_down) << run.headwind_m_s << " m/s: " << to_string(o.phase) << ", wave-off "
                                << to_string(o.waveoff_reason) << " after " << o.samples << " samples";
    EXPECT_FALSE(o.undershoot);
    EXPECT_GT(o.sink_rate_m_s, 0.0);
    EXPECT_LT(o.sink_rate_m_s, c.campaign.max_sink_rate_m_s) << run.headwind_m_s << " m/s";
    // Longer into the wind: the same path over the ground at a lower ground speed.
    if (run.headwind_m_s > 0.0) {
      EXPECT_GT(o.touchdown_time_s, fly_approach(f, calm).touchdown_time_s);
    }
  }
  // Lanes fly eq 1 only.
  std::array<ApproachRun, kBatchLanes> runs{};
  EXPECT_THROW((ApproachFlightT<BatchScalar>(f, runs)), std::invalid_argument);
}

// The lateral axis on the approach: from an offset, a heading error and in
// a crosswind, both plants line up and touch down on the centreline crabbed
// into the wind; the pitch axis flies as it did.
TEST(ApproachFlight, BothAxesLineUpFromAnOffsetInACrosswind) {
  for (const char* model : {"paper", "b747-approach"}) {
    LoopConfig loop = std::string(model) == "paper" ? LoopConfig{} : b747_scaled_loop();
    if (std::string(model) == "paper") loop.finalize();
    ApproachConfig c = ApproachConfig::defaults("runway");
    c.finalize(loop);
    auto f = c.flight(loop);
    f.turbulence_enabled = false;
    ApproachRun run;
    run.seed = 3;
    run.lateral_offset_m = 60.0;
    run.heading_error_rad = -0.03;
    run.crosswind_m_s = 15.0 * 1852.0 / 3600.0;  // 15 kt from the right
    const auto pitch_only = fly_approach(f, run);
    f.lateral = true;
    const auto both = fly_approach(f, run);
    ASSERT_TRUE(both.touched_down) << model << ": " << to_string(both.phase) << ", " << to_string(both.waveoff_reason);
    // AC 20-57A's 27 ft, for one approach in a steady 15 kt crosswind.
    EXPECT_LT(std::abs(both.touchdown_lateral_m), 27.0 * 0.3048) << model;
    // Crabbed into the wind from the right: the nose right of the course, ψ ≈ crosswind / V.
    EXPECT_GT(both.touchdown_crab_rad, 0.5 * run.crosswind_m_s / f.airspeed_m_s) << model;
    EXPECT_LT(both.touchdown_crab_rad, 1.5 * run.crosswind_m_s / f.airspeed_m_s) << model;
    EXPECT_EQ(pitch_only.touchdown_lateral_m, 0.0);
    // The axes do not couple in these models: the pitch axis lands where it did
    // (an airframe's Dryden stream draws v as well, so only without turbulence).
    EXPECT_EQ(both.touchdown_point_m, pitch_only.touchdown_point_m) << model;
    EXPECT_EQ(both.sink_rate_m_s, pitch_only.sink_rate_m_s) << model;
  }
}

TEST(ApproachFlight, TheLateralAxisInLanesIsTheScalarOneBitForBit) {
  auto loop = LoopConfig{};
  loop.finalize();
  ApproachConfig c = ApproachConfig::defaults("runway");
  c.finalize(loop);
  auto f = c.flight(loop);
  f.lateral = true;
  std::array<ApproachRun, kBatchLanes> runs{};
  for (std::size_t l = 0; l < kBatchLanes; ++l) {
    runs[l] = draw_run(c.campaign, loop.params.aircraft, 11, l);
    runs[l].lateral_offset_m = 10.0 * static_cast<double>(l) - 35.0;  // none on the course: each lane moves
    runs[l].crosswind_m_s = 1.0 * static_cast<double>(l) - 4.0;
  }
  const auto lanes = ApproachFlightT<BatchScalar>(f, runs).fly();
  std::size_t landed = 0;
  for (const auto& o : lanes) landed += o.touched_down;
  EXPECT_GE(landed, kBatchLanes / 2);
  for (std::size_t l = 0; l < kBatchLanes; ++l) {
    EXPECT_EQ(lanes[l], fly_approach(f, runs[l])) << "lane " << l;
    if (lanes[l].touched_down) {
      EXPECT_NE(lanes[l].touchdown_lateral_m, 0.0) << "lane " << l;
    }
  }
}

// A campaign of the paper's plant on a profile's defaults.
CampaignRun default_campaign(const std::string& profile) {
  ApproachConfig c = ApproachConfig::defaults(profile);
  LoopConfig loop;
  loop.finalize();
  c.finalize(loop);
  CampaignRun run;
  run.flight = c.flight(loop);
  run.campaign = c.campaign;
  return run;
}

TEST(Campaign, TheSameWhateverTheThreadsAndTheLanes) {
  auto run = default_campaign("carrier");
  run.runs = 37;  // not a multiple of the lane count
  run.seed = 7;
  run.threads = 1;
  const auto one = run_campaign(run);
  run.threads = 2;
  EXPECT_EQ(run_campaign(run), one);
  run.threads = 3;
  run.batched = false;
  EXPECT_EQ(run_campaign(run), one) << "lane l of the batched flight is the scalar approach bit for bit";
  run.seed = 8;
  EXPECT_NE(run_campaign(run), one);
  std::uint64_t touched = 0;
  for (const auto& o : one) touched += o.touched_down || o.waved_off;
  EXPECT_EQ(touched, one.size());
}

TEST(Campaign, StatisticsAndTheFittedTail) {
  EXPECT_NEAR(normal_upper_tail(1.0, 0.0, 1.0), 0.158655253931457, 1e-12);
  EXPECT_NEAR(normal_upper_tail(-4.0, 0.0, 1.0), 1.0 - 3.167124183311992e-05, 1e-12);
  std::vector<ApproachOutcome> o(4);
  const double points[] = {50.0, 300.0, 310.0, 900.0};
  for (std::size_t i = 0; i < 4; ++i) {
    o[i].touched_down = true;
    o[i].touchdown_point_m = points[i];
    o[i].sink_rate_m_s = 1.0 + static_cast<double>(i);
  }
  o.push_back({});
  o.back().waved_off = true;
  o.back().waveoff_reason = WaveOffReason::kSinkRate;
  CampaignParams c;
  const auto s = summarize(o, c, ApproachGeometryParams::runway());
  EXPECT_EQ(s.runs, 5U);
  EXPECT_EQ(s.landed, 4U);
  EXPECT_EQ(s.waveoffs_by_reason[static_cast<std::size_t>(WaveOffReason::kSinkRate)], 1U);
  EXPECT_EQ(s.short_landing.count, 1U);
  EXPECT_EQ(s.long_landing.count, 1U);
  EXPECT_EQ(s.hard_landing.count, 1U) << "4 m/s";
  EXPECT_DOUBLE_EQ(s.short_landing.empirical, 0.2);
  EXPECT_DOUBLE_EQ(s.touchdown_point_m.mean, 390.0);
  EXPECT_FALSE(s.long_landing.within);
  // 1 in 5: the exact binomial interval, and nothing demonstrated by 5 runs.
  EXPECT_NEAR(s.short_landing.interval.low, 0.00505, 5e-6);
  EXPECT_NEAR(s.short_landing.interval.high, 0.71642, 5e-6);
  EXPECT_FALSE(s.short_landing.demonstrated);
  // The streamed figures are the two-pass ones.
  const auto d = dispersion_of(points);
  EXPECT_NEAR(s.touchdown_point_m.sigma, d.sigma, 1e-12 * d.sigma);
  EXPECT_EQ(s.touchdown_point_m.min, d.min);
  EXPECT_EQ(s.touchdown_point_m.max, d.max);
}

TEST(Campaign, ClopperPearsonIsTheExactBinomialInterval) {
  // With no event: (0, 1 − (a/2)^(1/N)); all events: ((a/2)^(1/N), 1).
  const auto none = clopper_pearson(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 1.0 - std::pow(0.025, 0.1), 1e-12);
  const auto all = clopper_pearson(10, 10);
  EXPECT_NEAR(all.low, std::pow(0.025, 0.1), 1e-12);
  EXPECT_EQ(all.high, 1.0);
  // 5 in 10 (the tabulated 0.1871, 0.8129), symmetric about 1/2.
  const auto half = clopper_pearson(5, 10);
  EXPECT_NEAR(half.low, 0.187086, 1e-6);
  EXPECT_NEAR(half.high, 1.0 - half.low, 1e-12);
  // A limit of 1e-6 takes about 3.69 million event-free runs to show at 95 %.
  EXPECT_GT(clopper_pearson(0, 3'600'000).high, 1e-6);
  EXPECT_LT(clopper_pearson(0, 3'700'000).high, 1e-6);
  EXPECT_THROW(clopper_pearson(3, 2), std::invalid_argument);
  EXPECT_THROW(clopper_pearson(0, 0), std::invalid_argument);
}

TEST(Campaign, StreamsEveryOutcomeOnceInRunOrder) {
  auto run = default_campaign("runway");
  run.runs = 45;
  run.threads = 3;
  std::vector<std::uint64_t> order;
  CampaignAccumulator streamed(run.campaign, run.flight.guidance.geometry);
  run_campaign(run, [&](const ApproachOutcome& o) {
    order.push_back(o.index);
    streamed.add(o);
  });
  ASSERT_EQ(order.size(), run.runs);
  for (std::uint64_t k = 0; k < run.runs; ++k) EXPECT_EQ(order[k], k);
  const auto all = run_campaign(run);
  const auto a = streamed.summary(), b = summarize(all, run.campaign, run.flight.guidance.geometry);
  EXPECT_EQ(a.landed, b.landed);
  EXPECT_EQ(a.touchdown_point_m.mean, b.touchdown_point_m.mean);
  EXPECT_EQ(a.sink_rate_m_s.sigma, b.sink_rate_m_s.sigma);
  // A sink that throws stops the campaign with its error.
  EXPECT_THROW(run_campaign(run, [](const ApproachOutcome& o) {
                 if (o.index == 20) throw std::runtime_error("disk full");
               }),
               std::runtime_error);
}

TEST(Campaign, DrawsStayInTheirBoundsAndDependOnlyOnSeedAndIndex) {
  CampaignParams c;
  const AircraftModelParams base;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const auto r = draw_run(c, base, 3, i);
    EXPECT_LE(std::abs(r.aircraft.gain_m_per_rad_s / base.gain_m_per_rad_s - 1.0), c.gain_dispersion);
    EXPECT_LE(std::abs(r.aircraft.tau1_s / base.tau1_s - 1.0), c.tau1_dispersion);
    EXPECT_LE(std::abs(r.aircraft.tau2_s / base.tau2_s - 1.0), c.tau2_dispersion);
    EXPECT_GE(r.deck_phase_rad, 0.0);
    EXPECT_LT(r.deck_phase_rad, 2.0 * std::numbers::pi);
  }
  EXPECT_EQ(draw_run(c, base, 3, 5).seed, draw_run(c, base, 3, 5).seed);
  EXPECT_NE(draw_run(c, base, 3, 5).seed, draw_run(c, base, 3, 6).seed);
}

TEST(Campaign, AWindBySpeedAndDirectionStaysInsideTheDemonstrationEnvelope) {
  CampaignParams c;
  c.wind = CampaignWind::kSpeedDirection;
  c.wind_speed_max_m_s = 30.0 * 1852.0 / 3600.0;  // beyond the envelope: draws are refused
  c.mass_dispersion = 0.1;
  c.cg_dispersion_mac = 0.08;
  const AircraftModelParams base;
  CampaignParams gaussian;  // the paper plant's draws, which the new ones follow
  double max_head = 0.0, max_tail = 0.0, max_cross = 0.0, min_mass = 2.0, max_mass = 0.0, max_cg = 0.0;
  for (std::uint64_t i = 0; i < 20000; ++i) {
    const auto r = draw_run(c, base, 4, i);
    const auto g = draw_run(gaussian, base, 4, i);
    ASSERT_EQ(r.seed, g.seed) << "the paper plant's draws stay where they were";
    ASSERT_EQ(r.aircraft, g.aircraft);
    ASSERT_EQ(r.initial_offset_m, g.initial_offset_m);
    EXPECT_EQ(g.mass_scale, 1.0);
    EXPECT_EQ(g.cg_shift_mac, 0.0);
    EXPECT_EQ(g.crosswind_m_s, 0.0);
    ASSERT_LE(r.headwind_m_s, c.max_headwind_m_s);
    ASSERT_LE(-r.headwind_m_s, c.max_tailwind_m_s);
    ASSERT_LE(std::abs(r.crosswind_m_s), c.max_crosswind_m_s);
    ASSERT_LE(std::hypot(r.headwind_m_s, r.crosswind_m_s), c.wind_speed_max_m_s + 1e-12);
    ASSERT_LE(std::abs(r.mass_scale - 1.0), c.mass_dispersion);
    ASSERT_LE(std::abs(r.cg_shift_mac), c.cg_dispersion_mac);
    max_head = std::max(max_head, r.headwind_m_s);
    max_tail = std::max(max_tail, -r.headwind_m_s);
    max_cross = std::max(max_cross, std::abs(r.crosswind_m_s));
    min_mass = std::min(min_mass, r.mass_scale);
    max_mass = std::max(max_mass, r.mass_scale);
    max_cg = std::max(max_cg, std::abs(r.cg_shift_mac));
  }
  // The envelope's edges are reached: every quadrant of the compass is drawn.
  EXPECT_GT(max_head, 0.95 * c.max_headwind_m_s);
  EXPECT_GT(max_tail, 0.95 * c.max_tailwind_m_s);
  EXPECT_GT(max_cross, 0.95 * c.max_crosswind_m_s);
  EXPECT_LT(min_mass, 0.91);
  EXPECT_GT(max_mass, 1.09);
  EXPECT_GT(max_cg, 0.079);
}

TEST(Campaign, TurbulenceLevelAndShearAreDrawnPerRunAndFlown) {
  CampaignParams c;
  c.turbulence_w20_min_m_s = 2.0;
  c.turbulence_w20_max_m_s = 15.0;
  c.shear_probability = 0.25;
  const AircraftModelParams base;
  std::uint64_t shears = 0;
  double lo = 100.0, hi = 0.0;
  constexpr std::uint64_t kRuns = 8000;
  for (std::uint64_t i = 0; i < kRuns; ++i) {
    const auto r = draw_run(c, base, 9, i);
    ASSERT_GE(r.w20_m_s, 2.0);
    ASSERT_LE(r.w20_m_s, 15.0);
    lo = std::min(lo, r.w20_m_s), hi = std::max(hi, r.w20_m_s);
    shears += r.shear;
    EXPECT_EQ(r.seed, draw_run(CampaignParams{}, base, 9, i).seed) << "the earlier draws stay";
  }
  EXPECT_LT(lo, 2.1);
  EXPECT_GT(hi, 14.9);
  EXPECT_NEAR(static_cast<double>(shears) / kRuns, 0.25, 0.02);
  const auto none = draw_run(CampaignParams{}, base, 9, 0);
  EXPECT_LT(none.w20_m_s, 0.0) << "not dispersed: the configured air's";
  EXPECT_FALSE(none.shear);
  // The run's air is what the airframe flies.
  AirframeChoice air;
  air.model = "b747-approach";
  air.wind = "logarithmic";
  air.w20_m_s = 7.0;
  ApproachRun r;
  r.headwind_m_s = 6.0;
  EXPECT_EQ(airframe_of_run(air, r).w20_m_s, 7.0);
  EXPECT_EQ(airframe_of_run(air, r).wind, "logarithmic");
  r.w20_m_s = 12.0;
  r.shear = true;
  const auto a = airframe_of_run(air, r);
  EXPECT_EQ(a.w20_m_s, 12.0);
  EXPECT_EQ(a.wind, "shear");
  EXPECT_EQ(a.wind_m_s, 6.0) << "the headwind is the wind at 200 ft";
}

TEST(Campaign, TheRadarNoiseIsDrawnPerRunAndMeasuredWith) {
  CampaignParams c;
  c.radar_sigma_max_m = 2.0;
  const AircraftModelParams base;
  double hi = 0.0;
  for (std::uint64_t i = 0; i < 4000; ++i) {
    const auto r = draw_run(c, base, 5, i);
    ASSERT_GE(r.radar_sigma_m, 0.0);
    ASSERT_LE(r.radar_sigma_m, 2.0);
    hi = std::max(hi, r.radar_sigma_m);
  }
  EXPECT_GT(hi, 1.99);
  EXPECT_LT(draw_run(CampaignParams{}, base, 5, 0).radar_sigma_m, 0.0);
  RadarNoise::Params noise;
  noise.white_sigma_m = 0.3;
  ApproachRun r;
  EXPECT_EQ(radar_noise_of_run(noise, r), noise) << "not drawn: the configured noise";
  r.radar_sigma_m = 1.5;
  EXPECT_EQ(radar_noise_of_run(noise, r).white_sigma_m, 1.5);
  EXPECT_EQ(radar_noise_of_run(noise, r).sine_amplitude_m, noise.sine_amplitude_m);
  // Dispersed, a campaign of the paper's plant still flies the same in lanes as alone.
  auto run = default_campaign("runway");
  run.campaign.radar_sigma_max_m = 1.0;
  run.runs = 19;
  run.seed = 4;
  const auto lanes = run_campaign(run);
  run.batched = false;
  EXPECT_EQ(run_campaign(run), lanes);
}

TEST(ApproachConfig, TheCampaignsWindAndWeightAreCheckedAgainstTheAircraft) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  LoopConfig paper;
  paper.finalize();
  ApproachConfig c = ApproachConfig::defaults("runway");
  c.campaign_wind = "gusty";
  c.explicitly_set.insert("montecarlo.wind");
  EXPECT_NE(message([&] { c.finalize(paper); }).find("montecarlo.wind = \"gusty\": expected one of headwind, speed-direction"),
            std::string::npos);
  c = ApproachConfig::defaults("runway");
  c.campaign.mass_dispersion = 0.1;
  c.explicitly_set.insert("montecarlo.mass_dispersion");
  EXPECT_NE(message([&] { c.finalize(paper); }).find("has no weight or c.g."), std::string::npos);
  c = ApproachConfig::defaults("runway");
  c.campaign.turbulence_w20_max_m_s = 10.0;
  c.explicitly_set.insert("montecarlo.turbulence_w20_max_m_s");
  EXPECT_NE(message([&] { c.finalize(paper); }).find("flies the paper's input turbulence"), std::string::npos);
  LoopConfig b747;
  b747.params.airframe.model = "b747-approach";
  b747.finalize();
  c = ApproachConfig::defaults("runway");
  c.campaign_wind = "speed-direction";
  c.explicitly_set.insert("montecarlo.wind");
  c.finalize(b747);
  EXPECT_EQ(c.guidance.nominal_ground_speed_m_s, c.airspeed_m_s) << "no one mean headwind";
  EXPECT_NE(message([&] { (void)c.flight(b747); }).find("montecarlo.wind = \"speed-direction\""), std::string::npos)
      << "calm air cannot carry the drawn wind";
}

TEST(ApproachFlight, AHeavier747FliesFasterAndLandsSooner) {
  const LoopConfig loop = b747_scaled_loop();
  ApproachConfig c = ApproachConfig::defaults("runway");
  c.finalize(loop);
  auto f = c.flight(loop);
  f.turbulence_enabled = false;
  ApproachRun light, heavy;
  light.seed = heavy.seed = 5;
  light.mass_scale = 0.85, light.cg_shift_mac = -0.08;
  heavy.mass_scale = 1.15, heavy.cg_shift_mac = 0.08;
  ApproachFlight h(f, std::span<const ApproachRun>(&heavy, 1));
  EXPECT_DOUBLE_EQ(h.approach_aircraft(0).ground_speed_m_s(), std::sqrt(1.15) * f.airspeed_m_s) << "still air";
  const auto a = fly_approach(f, light), b = fly_approach(f, heavy);
  ASSERT_TRUE(a.touched_down && b.touched_down) << to_string(a.waveoff_reason) << ", " << to_string(b.waveoff_reason);
  EXPECT_LT(b.touchdown_time_s, a.touchdown_time_s);
  EXPECT_LT(a.sink_rate_m_s, c.campaign.max_sink_rate_m_s);
  EXPECT_LT(b.sink_rate_m_s, c.campaign.max_sink_rate_m_s);
}

TEST(Lanes, TheLanesLogarithmAndGaussianAreTheScalarOnesBitForBit) {
  Xoshiro256ss src(11);
  double x[8], y[8];
  for (int rep = 0; rep < 2000; ++rep) {
    for (auto& v : x) v = std::ldexp(src.uniform() + 1e-300, static_cast<int>(src.next_u64() % 200) - 100);
    if (rep == 0) x[3] = 0.0, x[4] = -1.0, x[5] = 5e-320;  // the edge cases go the scalar way
    deterministic_log_lanes(x, y);
    for (int l = 0; l < 8; ++l) {
      if (std::isnan(y[l])) EXPECT_TRUE(std::isnan(deterministic_log(x[l])));
      else EXPECT_EQ(y[l], deterministic_log(x[l])) << x[l];
    }
  }
  std::array<Xoshiro256ss, 8> a, b;
  for (std::size_t l = 0; l < 8; ++l) a[l].reseed(100 + l), b[l].reseed(100 + l);
  std::array<Xoshiro256ss*, 8> pa;
  for (std::size_t l = 0; l < 8; ++l) pa[l] = &a[l];
  b[2].gaussian();  // lanes out of step: some with a spare, some without
  a[2].gaussian();
  for (int rep = 0; rep < 1000; ++rep) {
    double g[8];
    gaussian_lanes(pa, g);
    for (std::size_t l = 0; l < 8; ++l) ASSERT_EQ(g[l], b[l].gaussian()) << "lane " << l << " draw " << rep;
  }
}

TEST(ApproachConfigTest, TheProfilePicksTheDefaultsAndASetKeyKeepsItsValue) {
  const auto& table = approach_parameter_table();
  LoopConfig loop;
  loop.finalize();
  ApproachConfig c;
  c.explicitly_set.insert(table.apply_assignment(c, "approach.profile=carrier"));
  c.explicitly_set.insert(table.apply_assignment(c, "approach.target_wire=2"));
  c.finalize(loop);
  EXPECT_EQ(c.guidance.geometry.profile, ApproachProfile::kCarrier);
  EXPECT_DOUBLE_EQ(c.guidance.geometry.glide_slope_deg, 3.5);
  EXPECT_DOUBLE_EQ(c.guidance.geometry.aim_point_m, 54.0) << "half a spacing before the 2-wire";
  EXPECT_DOUBLE_EQ(c.campaign.long_limit_m, 84.0) << "the last wire";
  EXPECT_DOUBLE_EQ(c.guidance.nominal_ground_speed_m_s, 65.0 - 13.0);
  ApproachConfig bad;
  table.apply_assignment(bad, "approach.profile=ship");
  try {
    bad.finalize(loop);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("approach.profile"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("carrier"), std::string::npos) << e.what();
  }
  ApproachConfig wide;
  wide.explicitly_set.insert(table.apply_assignment(wide, "waveoff.window_end_s=20"));
  EXPECT_THROW(wide.finalize(loop), ConfigError);
}

TEST(Campaign, TheLateralDrawsComeLastAndAreJudged) {
  auto run = default_campaign("runway");
  run.runs = 64;
  run.seed = 5;
  const auto pitch = run_campaign(run);
  const auto plain = run.campaign;
  run.campaign.lateral_offset_sigma_m = 30.0;
  run.campaign.heading_error_sigma_rad = 0.02;
  run.campaign.crosswind_sigma_m_s = 3.0;
  for (std::uint64_t i = 0; i < 64; ++i) {
    auto a = draw_run(plain, run.aircraft, 5, i), b = draw_run(run.campaign, run.aircraft, 5, i);
    EXPECT_EQ(a.initial_offset_m, b.initial_offset_m);  // every earlier draw as it was
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.crosswind_m_s, 0.0);
    EXPECT_EQ(a.headwind_m_s, b.headwind_m_s);
  }
  EXPECT_EQ(run_campaign(run), pitch) << "drawn but not flown: the pitch axis's campaign is unchanged";
  run.flight.lateral = true;
  const auto both = run_campaign(run);
  const auto s = summarize(both, run.campaign, run.flight.guidance.geometry);
  EXPECT_EQ(s.touchdown_lateral_m.count, s.landed);
  EXPECT_GT(s.touchdown_lateral_m.sigma, 0.0);
  EXPECT_EQ(s.lateral_within, std::abs(s.touchdown_lateral_m.low_2sigma) <= run.campaign.lateral_limit_m &&
                                  std::abs(s.touchdown_lateral_m.high_2sigma) <= run.campaign.lateral_limit_m);
}

}  // namespace
}  // namespace als
