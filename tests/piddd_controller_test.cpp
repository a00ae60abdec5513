// The PIDDD controller of eqs 7–8 and its low-pass of eq 9.

#include "als/blocks/piddd_controller.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "paper_period.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

using test::kDt;

TEST(LowPassFilter, StepResponseIsOneMinusAToTheN) {
  const LowPassFilter::Params p{2.903};
  LowPassFilter f(p, kDt);
  const double a = std::exp(-kDt * 2.903);
  EXPECT_DOUBLE_EQ(f.pole(), a);
  for (int n = 1; n <= 200; ++n) EXPECT_NEAR(f.step(1.0), 1.0 - std::pow(a, n), 1e-14) << n;
}

TEST(PidddController, IntegralActionIsTheTrapezoidRule) {
  // δINT(n) = (K0/KI) Σ [ze(k) + ze(k−1)]/2 Δt, with ze(−1) = 0 (eq 7).
  PidddController::Params p;
  PidddController c(p, kDt);
  std::vector<double> ze;
  for (int n = 0; n < 500; ++n) ze.push_back(std::sin(0.01 * n) + 0.3 * std::cos(0.13 * n));
  double trapezoid = 0.0;
  for (int n = 0; n < 500; ++n) {
    c.step(ze[static_cast<std::size_t>(n)], 0.0, 0.0);
    const double prev = n == 0 ? 0.0 : ze[static_cast<std::size_t>(n - 1)];
    trapezoid += 0.5 * (ze[static_cast<std::size_t>(n)] + prev) * kDt;
    ASSERT_NEAR(c.state().integral_rad, p.k0_rad_per_m / p.ki_s * trapezoid, 1e-13) << n;
  }
}

TEST(PidddController, RawCommandIsEq8AndTheOutputIsEq9) {
  PidddController::Params p;
  p.kp = 1.3;
  p.kd_s = 0.7;
  p.kdd_s2 = 0.2;
  PidddController c(p, kDt);
  const double a = std::exp(-kDt * p.low_pass.corner_rad_s);
  double lp = 0.0, integral = 0.0, prev = 0.0;
  for (int n = 0; n < 50; ++n) {
    const double ze = 0.1 * n, rate = 0.5 - 0.01 * n, acc = 0.02 * n;
    const double cmd = c.step(ze, rate, acc);
    integral += p.k0_rad_per_m / p.ki_s * (ze + prev) / 2.0 * kDt;         // eq 7
    prev = ze;
    const double raw = p.k0_rad_per_m * (1.3 * ze + 0.7 * rate + 0.2 * acc) + integral;  // eq 8
    lp = a * lp + (1.0 - a) * raw;                                           // eq 9
    EXPECT_NEAR(c.state().raw_cmd_rad, raw, 1e-14);
    EXPECT_NEAR(cmd, lp, 1e-14);
  }
}

TEST(PidddController, NoLimitByDefault) {
  PidddController c;
  double cmd = 0.0;
  for (int n = 0; n < 2000; ++n) cmd = c.step(100.0, 0.0, 0.0);
  EXPECT_GT(cmd, 10.0);
  EXPECT_FALSE(c.state().saturated);
}

TEST(PidddController, LimitClampsAndAntiWindupStopsTheIntegrator) {
  PidddController::Params p;
  p.limit_enabled = true;
  p.limit_rad = 0.2;
  PidddController plain(p, kDt);
  p.anti_windup = true;
  PidddController guarded(p, kDt);
  // 40 s of a large positive error, then it reverses.
  for (int n = 0; n < 800; ++n) {
    EXPECT_LE(plain.step(10.0, 0.0, 0.0), 0.2);
    EXPECT_LE(guarded.step(10.0, 0.0, 0.0), 0.2);
  }
  EXPECT_TRUE(plain.state().saturated);
  EXPECT_GT(plain.state().integral_rad, 1.0);        // wound up: 0.0787/15 · 10 · 40 ≈ 2.1
  EXPECT_LT(guarded.state().integral_rad, 0.2);      // held near the limit
  // After the reversal to e = −5 m the guarded controller leaves the limit
  // at once; the plain one must first unwind ≈ 1.5 rad at K0/KI · 5 ≈
  // 0.026 rad/s, about a minute (1200 samples).
  int plain_left = -1, guarded_left = -1;
  for (int n = 0; n < 4000 && (plain_left < 0 || guarded_left < 0); ++n) {
    if (plain.step(-5.0, 0.0, 0.0) < 0.2 && plain_left < 0) plain_left = n;
    if (guarded.step(-5.0, 0.0, 0.0) < 0.2 && guarded_left < 0) guarded_left = n;
  }
  ASSERT_GE(guarded_left, 0);
  ASSERT_GE(plain_left, 0);
  EXPECT_LT(guarded_left, 5);
  EXPECT_GT(plain_left, 600);
}

TEST(PidddController, RejectsBadGains) {
  PidddController::Params p;
  p.ki_s = 0.0;  // divides K0 in eq 7
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_pass.corner_rad_s = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "omega_c_rad_s");
  }
}

}  // namespace
}  // namespace als
