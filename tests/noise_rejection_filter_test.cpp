// The noise-rejection filter of eqs 10–11: unit gain with an exact onboard
// model (complementarity), and the attenuation of the position path.

#include "als/blocks/noise_rejection_filter.hpp"

#include <cmath>
#include <complex>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "paper_period.hpp"

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

using test::kDt;

// Amplitude of a sinusoid of frequency w in y[n0, n1) by least squares on
// [sin, cos, 1].
double fitted_amplitude(const std::vector<double>& y, double w, std::size_t n0) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(y.size() - n0), 3);
  Eigen::VectorXd Y(X.rows());
  for (std::size_t n = n0; n < y.size(); ++n) {
    const auto r = static_cast<Eigen::Index>(n - n0);
    const double t = static_cast<double>(n) * kDt;
    X(r, 0) = std::sin(w * t);
    X(r, 1) = std::cos(w * t);
    X(r, 2) = 1.0;
    Y(r) = y[n];
  }
  const Eigen::Vector3d c = X.colPivHouseholderQr().solve(Y);
  return std::hypot(c[0], c[1]);
}

TEST(NoiseRejectionFilter, PassesAConstantPositionWithUnitGain) {
  NoiseRejectionFilter f;
  double y = 0.0;
  for (int n = 0; n < 2000; ++n) y = f.step(12.5);  // model at rest: v = a = 0
  EXPECT_NEAR(y, 12.5, 1e-9);
}

TEST(NoiseRejectionFilter, AttenuatesA4RadPerSecondSineOnThePositionPath) {
  // Position path alone: ω² / (s² + 2ζω s + ω²) at 4 rad/s is
  // 1 / |(1 − 16) + j 5.6| = 0.062456, times the hold's sin(ωΔt/2)/(ωΔt/2)
  // = 0.998334: 0.062352.
  NoiseRejectionFilter f;
  std::vector<double> y;
  for (int n = 0; n < 4000; ++n) y.push_back(f.step(std::sin(4.0 * n * kDt)));
  const double expected = 1.0 / std::abs(std::complex<double>(1.0 - 16.0, 2.0 * 0.7 * 4.0)) *
                          std::sin(4.0 * kDt / 2.0) / (4.0 * kDt / 2.0);
  EXPECT_NEAR(fitted_amplitude(y, 4.0, 1000), expected, 0.005 * expected);
}

// Runs the filter on an aircraft flying a pitch command, the onboard model
// exact; returns the largest |y(n) − z(t_n + Δt/2)| after the start-up.
double complementarity_error(const NoiseRejectionFilter::Params& p) {
  const AircraftModel::Params aircraft;
  NoiseRejectionFilter f(p, aircraft, kDt);
  AircraftModel plane(aircraft, kDt);
  double worst = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const double cmd = 0.05 * std::sin(0.3 * n * kDt) + 0.03 * std::cos(1.1 * n * kDt);
    const double z_now = plane.altitude_m();
    const double y = f.step(z_now);
    f.drive_model(cmd);
    plane.step(cmd);
    // The held inputs delay by half a sample: y(n) is the position at t_n + Δt/2.
    const double z_mid = 0.5 * (z_now + plane.altitude_m());
    if (n > 400) worst = std::max(worst, std::abs(y - z_mid));
  }
  return worst;
}

TEST(NoiseRejectionFilter, HasUnitGainWithAnExactOnboardModel) {
  // The aircraft climbs and weaves by metres; y follows it to a millimetre.
  const NoiseRejectionFilter::Params unit_gain;
  EXPECT_LT(complementarity_error(unit_gain), 1e-3);
  // Without the model's rate path (Φ = 0) y lags by centimetres to metres.
  NoiseRejectionFilter::Params no_rate;
  no_rate.phi_s = 0.0;
  EXPECT_GT(complementarity_error(no_rate), 0.05);
}

TEST(NoiseRejectionFilter, OnboardModelIsTheAircraftModelDrivenByTheCommand) {
  NoiseRejectionFilter f;
  AircraftModel twin;
  for (int n = 0; n < 100; ++n) {
    f.drive_model(0.1);
    twin.step(0.1);
  }
  EXPECT_EQ(f.onboard_model().state(), twin.state());
}

TEST(NoiseRejectionFilter, RejectsBadParameters) {
  NoiseRejectionFilter::Params p;
  p.zeta = 0.0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.omega_rad_s = -1.0;
  EXPECT_THROW(p.validate(), ParameterError);
}

}  // namespace
}  // namespace als
