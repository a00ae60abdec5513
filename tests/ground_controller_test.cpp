// GroundController: the composition of the blocks in model.md's order, its
// snapshot and restore, and a step that allocates nothing.

#include "als/loop/aircraft_track.hpp"
#include "als/loop/ground_controller.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "als/blocks/parameter_error.hpp"

// Counts every global allocation of this test program while armed. The
// replacements pair malloc with free; GCC 12, inlining them, takes the free
// for a mismatch with operator new.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace als {
namespace {

GroundController::Params with_noise_filter(bool on) {
  GroundController::Params p;
  p.noise_filter_enabled = on;
  return p;
}

TEST(GroundController, ComposesTrackerAndControllerInOrder) {
  const GroundController::Params p;
  GroundController g(p);
  AlphaBetaGammaFilter abg(p.tracker, p.dt_s);
  PidddController piddd(p.controller, p.dt_s);
  for (int n = 0; n < 300; ++n) {
    const double x = 0.01 * n, r = 1.0;
    const auto c = g.step(x, r);
    const auto& s = abg.step(r - x);  // e(n) = r(n) − x(n)
    EXPECT_EQ(c.pitch_cmd_rad, piddd.step(s.ze_m, s.ze_rate_m_s, s.ze_acc_m_s2));
    EXPECT_EQ(c.error_m, r - x);
    EXPECT_EQ(c.position_m, x);
  }
}

TEST(GroundController, WithNoiseFilterTheErrorUsesTheBlendedPosition) {
  const auto p = with_noise_filter(true);
  GroundController g(p);
  NoiseRejectionFilter nrf(p.noise_filter, p.onboard_model, p.dt_s);
  AlphaBetaGammaFilter abg(p.tracker, p.dt_s);
  PidddController piddd(p.controller, p.dt_s);
  for (int n = 0; n < 300; ++n) {
    const double x = 0.3 * std::sin(0.2 * n), r = 1.0;
    const auto c = g.step(x, r);
    const double y = nrf.step(x);                       // eqs 10–11: y(n)
    const auto& s = abg.step(r - y);                    // e(n) = r(n) − y(n)
    const double cmd = piddd.step(s.ze_m, s.ze_rate_m_s, s.ze_acc_m_s2);
    nrf.drive_model(cmd);
    EXPECT_EQ(c.position_m, y);
    EXPECT_EQ(c.pitch_cmd_rad, cmd);
  }
}

TEST(GroundController, SnapshotAndRestoreReproduceTheFuture) {
  GroundController g(with_noise_filter(true));
  for (int n = 0; n < 50; ++n) g.step(0.02 * n, 1.0);
  const auto snapshot = g.state();
  std::vector<double> first;
  for (int n = 0; n < 50; ++n) first.push_back(g.step(1.0 - 0.01 * n, 1.0).pitch_cmd_rad);
  EXPECT_NE(g.state(), snapshot);
  g.reset(snapshot);
  EXPECT_EQ(g.state(), snapshot);
  for (int n = 0; n < 50; ++n) EXPECT_EQ(g.step(1.0 - 0.01 * n, 1.0).pitch_cmd_rad, first[static_cast<std::size_t>(n)]);
}

TEST(GroundController, ResetStartsTheFilterAtTheGivenAltitude) {
  GroundController g(with_noise_filter(true));
  g.reset(300.0);
  // Holding 300 m at 300 m: no false step into the loop.
  for (int n = 0; n < 100; ++n) EXPECT_NEAR(g.step(300.0, 300.0).pitch_cmd_rad, 0.0, 1e-12);
}

TEST(GroundController, CoastingFeedsTheFilterItsOwnPrediction) {
  GroundController g;
  for (int n = 0; n < 1000; ++n) g.step(0.01 * n, 1.0);  // a ramp in the error, settled
  const double zp = g.tracker().predicted_error_m();
  const auto c = g.coast(1.0);
  EXPECT_NEAR(c.error_m, zp, 1e-12);  // r − (r − zp), rounded
  // On a ramp the prediction is exact, so coasting continues the ramp.
  EXPECT_NEAR(g.state().tracker.ze_rate_m_s, -0.01 / 0.05, 1e-3);
}

TEST(GroundController, StepAllocatesNothing) {
  for (bool nrf : {false, true}) {
    GroundController g(with_noise_filter(nrf));
    g_allocations = 0;
    g_counting = true;
    double sink = 0.0;
    for (int n = 0; n < 10000; ++n) sink += g.step(0.001 * n, 1.0).pitch_cmd_rad;
    const auto snapshot = g.state();
    g.reset(snapshot);
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << "noise filter " << nrf;
    EXPECT_TRUE(std::isfinite(sink));
  }
  // The counter works: a vector allocates.
  g_allocations = 0;
  g_counting = true;
  std::vector<int> v(10);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(AircraftTrack, ItsRealTimePathAllocatesNothing) {
  // What als-tracker does per sample and per deadline, including a new
  // track, refused samples, coasting, lost and re-acquisition.
  AircraftTrack::Params p;
  p.control.noise_filter_enabled = true;
  p.lost_after_s = 0.2;
  g_allocations = 0;
  g_counting = true;
  AircraftTrack t(p);
  t = AircraftTrack(p);
  t.start({0, 100.0, 1000.0, 0.0});
  AircraftTrack::Output o;
  double sink = 0.0;
  for (std::uint64_t n = 0; n < 2000; ++n) {
    const double alt = n % 97 == 5 ? std::nan("") : (n % 89 == 7 ? 200.0 : 100.0 + 0.01 * static_cast<double>(n % 13));
    const RadarMeasurement m{n, alt, 1000.0, 0.01};
    if (n % 400 > 390) {
      sink += t.coast().command.pitch_cmd_rad;  // a stretch without samples: coasting, then lost
      continue;
    }
    if (check_measurement(m, p.validation) == SampleFate::kUsed && t.on_sample(m, &o) == SampleFate::kUsed)
      sink += o.command.pitch_cmd_rad;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GE(t.status().reacquisitions, 1U);
}

TEST(GroundController, ValidatesEveryBlock) {
  GroundController::Params p;
  p.dt_s = 0.0;
  EXPECT_THROW(GroundController{p}, ParameterError);
  p = {};
  p.tracker.alpha = 3.0;
  EXPECT_THROW(GroundController{p}, ParameterError);
  p = {};
  p.noise_filter.zeta = -1.0;
  EXPECT_THROW(GroundController{p}, ParameterError);
}

}  // namespace
}  // namespace als
