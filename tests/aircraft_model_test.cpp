// The aircraft of eq 1 against its closed-form unit-step response, and the
// integrator's order.

#include "als/blocks/aircraft_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

// z(t) = G [t − (τ1 + τ2) + (τ1² e^(−t/τ1) − τ2² e^(−t/τ2)) / (τ1 − τ2)]
double analytic_step(const AircraftModel::Params& p, double t) {
  const double t1 = p.tau1_s, t2 = p.tau2_s;
  return p.gain_m_per_rad_s *
         (t - (t1 + t2) + (t1 * t1 * std::exp(-t / t1) - t2 * t2 * std::exp(-t / t2)) / (t1 - t2));
}

// Largest |z − z_analytic| over [0, T] for a unit step input.
double max_step_error(double dt_s, double horizon_s) {
  const AircraftModel::Params p;
  AircraftModel plant(p, dt_s);
  double worst = 0.0;
  const int n = static_cast<int>(std::lround(horizon_s / dt_s));
  for (int i = 1; i <= n; ++i) {
    plant.step(1.0);
    worst = std::max(worst, std::abs(plant.altitude_m() - analytic_step(p, i * dt_s)));
  }
  return worst;
}

TEST(AircraftModel, UnitStepMatchesTheClosedForm) {
  // RK4's global error at Δt = 0.05 s is O(Δt⁴) ≈ 1e-7 m over 60 s here.
  EXPECT_LT(max_step_error(0.05, 60.0), 1e-6);
}

TEST(AircraftModel, Rk4IsFourthOrder) {
  // Halving Δt divides the error by 2⁴ = 16 (log2 ratio 4); a third-order
  // method gives 3. At Δt = 0.2 s the ratio is still 17.7, outside the
  // asymptotic range, so the check starts at 0.1 s.
  const double e1 = max_step_error(0.1, 20.0);
  const double e2 = max_step_error(0.05, 20.0);
  const double e3 = max_step_error(0.025, 20.0);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.1);
}

TEST(AircraftModel, DerivativeIsTheOdeOfEq1) {
  const AircraftModel plant;
  const AircraftModel::State x(3.0, 0.5, -0.2);
  const auto d = plant.derivative(x, 0.1);
  EXPECT_DOUBLE_EQ(d[0], 0.5);
  EXPECT_DOUBLE_EQ(d[1], -0.2);
  // τ1 τ2 z⃛ = G u − ż − (τ1 + τ2) z̈ = 0.5 − 0.5 + 0.48 = 0.48
  EXPECT_NEAR(d[2], 0.48 / 1.4, 1e-15);
}

TEST(AircraftModel, SteadyClimbRateIsGTimesInput) {
  AircraftModel plant;
  for (int i = 0; i < 2000; ++i) plant.step(0.02);
  EXPECT_NEAR(plant.climb_rate_m_s(), 5.0 * 0.02, 1e-9);
  EXPECT_NEAR(plant.vertical_acc_m_s2(), 0.0, 1e-9);
}

TEST(AircraftModel, SplitIntervalsConvergeToTheClosedForm) {
  // The real-time sim splits samples where commands arrive: pieces of 0.013 s
  // and 0.037 s are still fourth-order RK4 and stay on the analytic step.
  const AircraftModel::Params p;
  AircraftModel plant(p, 0.05);
  for (int i = 1; i <= 400; ++i) {
    plant.advance(1.0, 0.013);
    plant.advance(1.0, 0.037);
  }
  EXPECT_NEAR(plant.altitude_m(), analytic_step(p, 20.0), 1e-6);
  AircraftModel whole(p, 0.05), split(p, 0.05);
  whole.step(0.3);
  split.advance(0.3, 0.05);
  EXPECT_EQ(whole.state(), split.state());  // step() is advance(Δt), bit for bit
}

TEST(AircraftModel, RejectsBadParameters) {
  AircraftModel::Params p;
  p.tau1_s = 0.0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.gain_m_per_rad_s = std::nan("");
  EXPECT_THROW(p.validate(), ParameterError);
  EXPECT_THROW(AircraftModel(AircraftModel::Params{}, -0.05), ParameterError);
}

}  // namespace
}  // namespace als
