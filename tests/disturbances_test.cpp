// Turbulence and radar noise: the statistics they claim, and their seeding.

#include "als/blocks/disturbances.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "paper_period.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

using test::kDt;

TEST(Turbulence, IsFirstOrderLowPassedWhiteNoise) {
  // w(n) = b w(n−1) + (1 − b) g(n): var w = σ² (1 − b)/(1 + b), lag-1
  // correlation b.
  const Turbulence::Params p{0.5, 0.3};
  Turbulence t(p, kDt, 99);
  const double b = std::exp(-0.3 * kDt);
  constexpr int kWarm = 5000, kN = 2000000;
  double prev = 0.0, s2 = 0.0, s11 = 0.0;
  for (int n = 0; n < kWarm + kN; ++n) {
    const double w = t.step();
    if (n >= kWarm) {
      s2 += w * w;
      s11 += w * prev;
    }
    prev = w;
  }
  const double var = s2 / kN;
  // Correlation time 1/(1 − b) ≈ 67 samples: relative standard error of the
  // variance ≈ sqrt(2·2·67/N) ≈ 1.2 %; 6 % is 5 sigma.
  EXPECT_NEAR(var / (0.25 * (1 - b) / (1 + b)), 1.0, 0.06);
  EXPECT_NEAR(s11 / s2, b, 2e-3);
}

TEST(Turbulence, SameSeedSameSequence) {
  Turbulence a(Turbulence::Params{}, kDt, 5), b(Turbulence::Params{}, kDt, 5), c(Turbulence::Params{}, kDt, 6);
  bool differs = false;
  for (int n = 0; n < 500; ++n) {
    const double w = a.step();
    EXPECT_EQ(w, b.step());
    differs = differs || w != c.step();
  }
  EXPECT_TRUE(differs);
  a.reset(5);
  b.reset(5);
  EXPECT_EQ(a.step(), b.step());
}

TEST(RadarNoise, IsTheConfiguredSine) {
  const RadarNoise::Params p{0.5, 4.0, 0.3, 0.0};
  RadarNoise r(p, kDt, 1);
  for (int n = 0; n < 100; ++n) EXPECT_DOUBLE_EQ(r.step(), 0.5 * std::sin(4.0 * n * kDt + 0.3)) << n;
}

TEST(RadarNoise, WhitePartHasTheConfiguredSigma) {
  const RadarNoise::Params p{0.0, 0.0, 0.0, 2.0};
  RadarNoise r(p, kDt, 3);
  constexpr int kN = 400000;
  double s2 = 0.0;
  for (int n = 0; n < kN; ++n) {
    const double v = r.step();
    s2 += v * v;
  }
  // sqrt(2/N) = 0.22 % relative; 1.5 % is well over 5 sigma.
  EXPECT_NEAR(s2 / kN, 4.0, 0.06);
}

TEST(Disturbances, RejectBadParameters) {
  Turbulence::Params t;
  t.sigma_rad = -1.0;
  EXPECT_THROW(t.validate(), ParameterError);
  RadarNoise::Params r;
  r.sine_frequency_rad_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(r.validate(), ParameterError);
}

}  // namespace
}  // namespace als
