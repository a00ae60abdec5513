// The closed loop: stable with the defaults, model.md's exact figures, the
// sample ordering, and seeded reproducibility.

#include "als/loop/closed_loop.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "als/analysis/costs.hpp"
#include "als/analysis/step_metrics.hpp"

namespace als {
namespace {

std::vector<ClosedLoop::Sample> run(Scenario s, double seconds, bool nrf = false, std::uint64_t seed = 1) {
  ClosedLoop::Params base;
  base.ground.noise_filter_enabled = nrf;
  ScenarioParams sp;
  sp.seed = seed;
  ClosedLoop loop(make_scenario(s, base, sp));
  std::vector<ClosedLoop::Sample> out;
  loop.run(static_cast<std::uint64_t>(std::lround(seconds / loop.dt_s())) + 1,
           [&](const ClosedLoop::Sample& x) { out.push_back(x); });
  return out;
}

std::vector<double> altitudes(const std::vector<ClosedLoop::Sample>& v) {
  std::vector<double> z;
  for (const auto& s : v) z.push_back(s.altitude_m);
  return z;
}

TEST(ClosedLoop, StepSettlesWithTheDefaults) {
  const auto z = altitudes(run(Scenario::kStep, 200.0));
  // Type-2 loop: zero steady-state error to a step.
  EXPECT_NEAR(z.back(), 1.0, 1e-4);
  for (double v : z) ASSERT_TRUE(std::isfinite(v));
}

TEST(ClosedLoop, StepFiguresMatchModelMd) {
  // model.md, "Figures of the default set" (exact z-domain figures; RK4
  // differs from them by under 1e-3 s in the crossings). The time to peak is
  // a tie: z(7.20 s) and z(7.25 s) differ by 4e-9 m.
  const auto m = step_metrics(altitudes(run(Scenario::kStep, 60.0)), 0.05, 1.0);
  EXPECT_NEAR(m.overshoot_pct, 37.8, 0.05);
  EXPECT_NEAR(m.rise_10_90_s, 2.62, 0.01);
  EXPECT_NEAR(m.rise_0_100_s, 4.48, 0.005);
  EXPECT_NEAR(m.time_to_peak_s, 7.225, 0.03);
  EXPECT_NEAR(m.settling_s, 22.30, 1e-9);

  const auto f = step_metrics(altitudes(run(Scenario::kStep, 60.0, true)), 0.05, 1.0);
  EXPECT_NEAR(f.overshoot_pct, 36.9, 0.05);
  EXPECT_NEAR(f.rise_10_90_s, 2.64, 0.005);
  EXPECT_NEAR(f.rise_0_100_s, 4.49, 0.005);
  EXPECT_NEAR(f.time_to_peak_s, 7.25, 1e-9);
  EXPECT_NEAR(f.settling_s, 22.25, 1e-9);
}

TEST(ClosedLoop, CommandActsFromItsOwnSample) {
  // model.md step 6: δc(n) is held over [t_n, t_n + Δt]. With the command
  // delayed one sample the aircraft would not move over the first interval.
  ClosedLoop::Params base;
  ClosedLoop loop(make_scenario(Scenario::kStep, base, ScenarioParams{}));
  const auto s0 = loop.step();
  const auto s1 = loop.step();
  ASSERT_GT(s0.pitch_cmd_rad, 0.0);
  AircraftModel plane(base.aircraft, base.ground.dt_s);
  plane.step(s0.pitch_cmd_rad);
  EXPECT_EQ(s1.altitude_m, plane.altitude_m());
  EXPECT_GT(s1.altitude_m, 0.0);
  // And sample 0 used x(0): e(0) = r(0) − z(0) = 1.
  EXPECT_EQ(s0.error_m, 1.0);
}

TEST(ClosedLoop, TurbulenceResponseIsStableAndBounded) {
  for (bool nrf : {false, true}) {
    const auto v = run(Scenario::kTurbulence, 600.0, nrf);
    double worst = 0.0;
    for (const auto& s : v) worst = std::max(worst, std::abs(s.altitude_m));
    // σ = 0.1 rad turbulence and 0.5 m radar noise move the aircraft by
    // decimetres to a metre; an unstable loop grows without bound in 600 s.
    EXPECT_LT(worst, 5.0) << nrf;
    EXPECT_GT(worst, 0.01) << nrf;
  }
}

TEST(ClosedLoop, NoiseFilterTradesControlNoiseForTurbulenceResponse) {
  // The paper's finding (Figures 7, 9–11): the filter takes radar noise out of
  // the command and lets more turbulence through.
  auto rms_cmd = [](const std::vector<ClosedLoop::Sample>& v) {
    double s = 0.0;
    for (const auto& x : v) s += x.pitch_cmd_rad * x.pitch_cmd_rad;
    return std::sqrt(s / static_cast<double>(v.size()));
  };
  ClosedLoop::Params base;
  ScenarioParams sp;
  const DisturbanceOverride noise_only{DisturbanceOverride::Mode::kOff, DisturbanceOverride::Mode::kOn};
  auto run_with = [&](bool nrf, DisturbanceOverride d) {
    auto b = base;
    b.ground.noise_filter_enabled = nrf;
    ClosedLoop loop(make_scenario(Scenario::kTurbulence, b, sp, d));
    std::vector<ClosedLoop::Sample> out;
    loop.run(2401, [&](const ClosedLoop::Sample& x) { out.push_back(x); });
    return out;
  };
  EXPECT_LT(rms_cmd(run_with(true, noise_only)), 0.5 * rms_cmd(run_with(false, noise_only)));
  const auto j_reg = integral_square_error(altitudes(run_with(false, {})), 0.05);
  const auto j_nrf = integral_square_error(altitudes(run_with(true, {})), 0.05);
  EXPECT_GT(j_nrf, j_reg);
}

TEST(ClosedLoop, SameSeedIsBitIdenticalOtherSeedDiffers) {
  const auto a = run(Scenario::kTurbulence, 30.0, true, 7);
  const auto b = run(Scenario::kTurbulence, 30.0, true, 7);
  const auto c = run(Scenario::kTurbulence, 30.0, true, 8);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].altitude_m, b[i].altitude_m) << i;
    ASSERT_EQ(a[i].pitch_cmd_rad, b[i].pitch_cmd_rad) << i;
    ASSERT_EQ(a[i].turbulence_rad, b[i].turbulence_rad) << i;
    differs = differs || a[i].altitude_m != c[i].altitude_m;
  }
  EXPECT_TRUE(differs);
}

TEST(ClosedLoop, ResetReplaysTheRun) {
  ClosedLoop loop(make_scenario(Scenario::kTurbulence, ClosedLoop::Params{}, ScenarioParams{}));
  std::vector<double> first;
  loop.run(200, [&](const ClosedLoop::Sample& s) { first.push_back(s.altitude_m); });
  loop.reset();
  std::size_t i = 0;
  loop.run(200, [&](const ClosedLoop::Sample& s) { EXPECT_EQ(s.altitude_m, first[i++]); });
}

TEST(ClosedLoop, SineAndRampAreFollowed) {
  const auto sine = run(Scenario::kSine, 120.0);
  // 0.5 rad/s is inside the 0.75 rad/s bandwidth: the aircraft follows with
  // gain between 0.5 and 2.
  double peak = 0.0;
  for (std::size_t i = sine.size() / 2; i < sine.size(); ++i) peak = std::max(peak, std::abs(sine[i].altitude_m));
  EXPECT_GT(peak, 0.5);
  EXPECT_LT(peak, 2.0);
  // Type 2: a ramp is followed with zero steady error.
  const auto ramp = run(Scenario::kRamp, 200.0);
  EXPECT_NEAR(ramp.back().altitude_m, ramp.back().reference_m, 1e-3);
}

TEST(ClosedLoop, OpenLoopStepIsThePlantAlone) {
  const auto v = run(Scenario::kOpenLoopStep, 10.0);
  AircraftModel plane;
  for (const auto& s : v) {
    EXPECT_EQ(s.altitude_m, plane.altitude_m());
    EXPECT_EQ(s.pitch_cmd_rad, 1.0);
    plane.step(1.0);
  }
}

TEST(ClosedLoop, GlideDescendsToTouchdown) {
  // 60 m level for 5 s, then −3 m/s: the reference reaches 0 m at 25 s. The
  // loop is slow (0.75 rad/s bandwidth, 22 s settling): 20 s of descent are
  // not enough for the type-2 loop to close its ramp lag (8.6 m measured at
  // the end of the descent) and the ramp's end overshoots to −7.3 m. The
  // paper's gains carry no feedforward of the plan. With the ramp over, the
  // aircraft settles on 0 m (−0.13 m at 90 s).
  const auto v = run(Scenario::kGlide, 90.0);
  EXPECT_EQ(v.front().altitude_m, 60.0);
  double worst = 0.0;
  for (const auto& s : v) worst = std::max(worst, std::abs(s.altitude_m - s.reference_m));
  EXPECT_LT(worst, 10.0);
  EXPECT_EQ(v.back().reference_m, 0.0);
  EXPECT_LT(std::abs(v.back().altitude_m), 0.5);
}

TEST(Scenario, NamesRoundTripAndUnknownNamesAreListed) {
  for (auto s : {Scenario::kStep, Scenario::kTurbulence, Scenario::kSine, Scenario::kRamp, Scenario::kOpenLoopStep})
    EXPECT_EQ(parse_scenario(to_string(s)), s);
  try {
    parse_scenario("flare");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("open-loop-step"), std::string::npos);
  }
}

}  // namespace
}  // namespace als
