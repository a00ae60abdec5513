// The linearised loop and its frequency response: the probing is sound (the
// loop is linear, the model reproduces ClosedLoop), the two ways agree, and
// the figures are model.md's.

#include "als/analysis/frequency_response.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "als/blocks/random.hpp"

namespace als {
namespace {

ClosedLoop::Params params(bool nrf) {
  ClosedLoop::Params p;
  p.ground.noise_filter_enabled = nrf;
  return p;
}

TEST(LinearLoop, TheLoopIsLinearSoProbingIsSound) {
  for (bool nrf : {false, true})
    for (auto cut : {LoopCut::kClosed, LoopCut::kOpen}) {
      LoopStepper s(params(nrf), cut);
      Xoshiro256ss rng(9);
      Eigen::VectorXd a(s.state_size()), b(s.state_size());
      for (Eigen::Index i = 0; i < a.size(); ++i) {
        a[i] = rng.gaussian();
        b[i] = rng.gaussian();
      }
      auto f = [&](const Eigen::VectorXd& x, double u) {
        s.set_state(x);
        const double y = s.step(u);
        return std::pair{s.state(), y};
      };
      const auto [xa, ya] = f(a, 0.3);
      const auto [xb, yb] = f(b, -1.1);
      const auto [xab, yab] = f(a + b, 0.3 - 1.1);
      EXPECT_LT((xab - xa - xb).norm(), 1e-12 * (1 + xab.norm())) << nrf;
      EXPECT_NEAR(yab, ya + yb, 1e-12 * (1 + std::abs(yab)));
    }
}

TEST(LinearLoop, StateSpaceModelReproducesTheClosedLoop) {
  for (bool nrf : {false, true}) {
    const auto m = linearize(params(nrf), LoopCut::kClosed);
    auto p = params(nrf);
    ClosedLoop loop(make_scenario(Scenario::kStep, p, ScenarioParams{}));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m.A.rows());
    for (int n = 0; n < 600; ++n) {
      const auto s = loop.step();
      const double y = (m.C * x)(0) + m.D * 1.0;
      ASSERT_NEAR(y, s.altitude_m, 1e-12) << "nrf " << nrf << " n " << n;
      x = m.A * x + m.B * 1.0;
    }
  }
}

TEST(LinearLoop, ClosedLoopHasUnitDcGainAndTheCutsAgree) {
  const auto T = linearize(params(false), LoopCut::kClosed);
  const auto L = linearize(params(false), LoopCut::kOpen);
  EXPECT_NEAR(std::abs(T.response(1e-5)), 1.0, 1e-6);  // type 2: no steady error
  for (double w : {0.1, 0.4, 0.85, 2.0, 10.0}) {
    const auto t = T.response(w), l = L.response(w);
    // e = r − x: T = L / (1 + L).
    EXPECT_LT(std::abs(t - l / (1.0 + l)), 1e-9 * std::abs(t)) << w;
  }
}

TEST(FrequencyResponse, SweepsAgreeWithTheExactResponse) {
  for (bool nrf : {false, true})
    for (auto cut : {LoopCut::kClosed, LoopCut::kOpen}) {
      const auto m = linearize(params(nrf), cut);
      for (double w : {0.2, 0.43, 0.85, 3.0}) {
        const auto exact = m.response(w);
        const auto swept = sweep_response(params(nrf), cut, w);
        EXPECT_LT(std::abs(swept - exact), 1e-3 * std::abs(exact)) << "nrf " << nrf << " w " << w;
      }
    }
}

TEST(FrequencyResponse, FiguresOfTheDefaultSetAreModelMd) {
  // model.md, "Figures of the default set (exact, z-domain)", given to three
  // digits; ours agree to 0.01 dB, 0.06°, 0.0015 rad/s (e.g. GM 9.278 dB where
  // model.md prints 9.27, the filter's peak 3.075 dB where it prints 3.08).
  struct Expected {
    bool nrf;
    double gm_db, pc_rad_s, pm_deg, gc_rad_s, cl_gm_db, cl_pm_deg, peak_db, peak_rad_s, bw_rad_s;
  };
  for (const auto& e : {Expected{false, 9.27, 0.846, 40.9, 0.387, 5.62, 35.3, 3.21, 0.431, 0.752},
                        Expected{true, 9.53, 0.861, 41.4, 0.387, 5.75, 36.8, 3.08, 0.427, 0.751}}) {
    const auto f = loop_figures(params(e.nrf));
    ASSERT_TRUE(f.stable) << e.nrf;
    EXPECT_NEAR(f.gain_margin_db, e.gm_db, 0.01) << e.nrf;
    EXPECT_NEAR(f.phase_crossover_rad_s, e.pc_rad_s, 0.0015) << e.nrf;
    EXPECT_NEAR(f.phase_margin_deg, e.pm_deg, 0.06) << e.nrf;
    EXPECT_NEAR(f.gain_crossover_rad_s, e.gc_rad_s, 0.0015) << e.nrf;
    EXPECT_NEAR(f.cl_gain_margin_db, e.cl_gm_db, 0.01) << e.nrf;
    EXPECT_NEAR(f.cl_phase_margin_deg, e.cl_pm_deg, 0.06) << e.nrf;
    EXPECT_NEAR(f.peak_db, e.peak_db, 0.01) << e.nrf;
    EXPECT_NEAR(f.peak_rad_s, e.peak_rad_s, 0.0015) << e.nrf;
    EXPECT_NEAR(f.bandwidth_rad_s, e.bw_rad_s, 0.0015) << e.nrf;
    // Poles strictly inside the unit circle, none left on it.
    EXPECT_LT(f.spectral_radius, 0.999) << e.nrf;
  }
}

TEST(FrequencyResponse, AnUnstableLoopHasNoFigures) {
  auto p = params(false);
  p.ground.controller.k0_rad_per_m = 1.0;  // ~13x the default loop gain: past the 9.3 dB margin
  const auto f = loop_figures(p);
  EXPECT_FALSE(f.stable);
  EXPECT_GE(f.spectral_radius, 1.0);
  EXPECT_TRUE(std::isnan(f.gain_margin_db));
  EXPECT_TRUE(std::isnan(f.peak_db));
}

TEST(FrequencyResponse, TheCommandLimitMakesTheLoopNonlinear) {
  auto p = params(false);
  p.ground.controller.limit_enabled = true;
  EXPECT_THROW(linearize(p, LoopCut::kClosed), std::invalid_argument);
}

}  // namespace
}  // namespace als

namespace als {
namespace {

TEST(FrequencyResponse, MarginsOfATextbookLoop) {
  // L(s) = 2 / (s (s + 1)(s + 2)): ∠L = −180° at ω = √2, where |L| = 2/(√2 √3 √6)
  // = 1/3, so GM = 20 log10 3 = 9.542 dB. The gain crossover solves
  // ω² (ω² + 1)(ω² + 4) = 4 (ω = 0.7494), PM = 180° − 90° − atan ω − atan(ω/2).
  const auto w = log_grid(0.01, 100.0, 20000);
  std::vector<std::complex<double>> l, t;
  for (double x : w) {
    const std::complex<double> s(0.0, x);
    const auto L = 2.0 / (s * (s + 1.0) * (s + 2.0));
    l.push_back(L);
    t.push_back(L / (1.0 + L));
  }
  const auto f = figures_from(to_bode(w, t, 180.0), to_bode(w, l, 0.0));
  EXPECT_NEAR(f.phase_crossover_rad_s, std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(f.gain_margin_db, 20.0 * std::log10(3.0), 1e-3);
  double lo = 0.1, hi = 2.0;  // bisection for the gain crossover
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (m * m * (m * m + 1) * (m * m + 4) > 4.0 ? hi : lo) = m;
  }
  EXPECT_NEAR(f.gain_crossover_rad_s, lo, 1e-3);
  EXPECT_NEAR(f.phase_margin_deg, 90.0 - (std::atan(lo) + std::atan(lo / 2.0)) * 180.0 / std::numbers::pi, 0.01);
}

}  // namespace
}  // namespace als
