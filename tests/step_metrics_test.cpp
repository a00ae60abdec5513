// Step metrics and costs against a second-order response in closed form.

#include "als/analysis/step_metrics.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "als/analysis/costs.hpp"

namespace als {
namespace {

// y(t) = 1 − e^(−ζωt) (cos ωd t + ζ/√(1−ζ²) sin ωd t): overshoot
// exp(−πζ/√(1−ζ²)), peak at π/ωd.
std::vector<double> second_order(double zeta, double w, double dt, double horizon) {
  const double wd = w * std::sqrt(1 - zeta * zeta);
  std::vector<double> y;
  for (int n = 0; n * dt <= horizon; ++n) {
    const double t = n * dt;
    y.push_back(1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  }
  return y;
}

TEST(StepMetrics, SecondOrderResponse) {
  const double zeta = 0.3, w = 2.0, dt = 0.001;
  const auto y = second_order(zeta, w, dt, 30.0);
  const auto m = step_metrics(y, dt, 1.0);
  const double wd = w * std::sqrt(1 - zeta * zeta);
  EXPECT_NEAR(m.overshoot_pct, 100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-3);
  EXPECT_NEAR(m.time_to_peak_s, std::numbers::pi / wd, dt);
  // First reach of 1: cos ωd t + k sin ωd t = 0 → t = (π − atan(1/k))/ωd.
  const double k = zeta / std::sqrt(1 - zeta * zeta);
  EXPECT_NEAR(m.rise_0_100_s, (std::numbers::pi - std::atan(1 / k)) / wd, 1e-6);
  // The envelope e^(−ζωt)/√(1−ζ²) bounds the settling time from above.
  EXPECT_LT(m.settling_s, -std::log(0.05 * std::sqrt(1 - zeta * zeta)) / (zeta * w));
  EXPECT_GT(m.settling_s, 2.0);
  EXPECT_NEAR(m.steady_state_error, 0.0, 1e-3);
}

TEST(StepMetrics, SettlingIsTheFirstSampleOfTheFinalStretchInTheBand) {
  const std::vector<double> y = {0.0, 0.5, 1.2, 0.9, 1.04, 0.97, 1.0, 1.0};
  const auto m = step_metrics(y, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(m.settling_s, 4 * 0.5);  // y[3] = 0.9 is the last outside ±5 %
  EXPECT_DOUBLE_EQ(m.time_to_peak_s, 1.0);
  EXPECT_NEAR(m.overshoot_pct, 20.0, 1e-12);
  EXPECT_NEAR(m.rise_10_90_s, (1 + (0.9 - 0.5) / 0.7) * 0.5 - 0.1, 1e-12);
}

TEST(StepMetrics, NeverReachingReportsNaN) {
  const std::vector<double> y = {0.0, 0.2, 0.4, 0.5};
  const auto m = step_metrics(y, 1.0, 1.0);
  EXPECT_TRUE(std::isnan(m.rise_0_100_s));
  EXPECT_TRUE(std::isnan(m.settling_s));
  EXPECT_THROW(step_metrics(y, 1.0, 0.0), std::invalid_argument);
}

TEST(Costs, TrapezoidOfTheSquaredError) {
  // ∫₀¹ (1 − t)² dt = 1/3; the trapezoid's error on a parabola is h²/6 · 1/2... small.
  std::vector<double> x;
  const double dt = 1e-3;
  for (int n = 0; n <= 1000; ++n) x.push_back(n * dt);
  EXPECT_NEAR(integral_square_error(x, dt, 1.0), 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(integral_square_error(x, dt, 0.0), 1.0 / 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(integral_square_error(std::vector<double>{2.0, 2.0}, 0.5), 0.5 * 4.0 * 0.5 * 2);
}

}  // namespace
}  // namespace als
