// Dryden turbulence: the scales against the data's check value, the two
// specifications' spectra against each other, and the sampled process's σ
// and Welch PSD against the analytic ones at three heights.
#include <cmath>

#include <gtest/gtest.h>

#include "als/analysis/power_spectrum.hpp"
#include "als/atmosphere/dryden_turbulence.hpp"
#include "als/loop/airframe_choice.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/units.hpp"

namespace als {
namespace {

TEST(DrydenScales, TheCheckValueAt500FeetAndLightTurbulence) {
  // h = 500 ft, W20 = 15 kt: Lu = 287.93 m, σu = 0.954 m/s, σw = 0.772 m/s.
  const auto s = dryden_low_altitude(500.0 * kFoot_m, w20_light_m_s());
  // To the digits given: within half a unit of the last.
  EXPECT_NEAR(s.length_u_m, 287.93, 0.005);
  EXPECT_NEAR(s.sigma_u_m_s, 0.954, 0.0005);
  EXPECT_NEAR(s.sigma_w_m_s, 0.772, 0.0005);
  EXPECT_DOUBLE_EQ(s.length_w_m, 500.0 * kFoot_m);
  EXPECT_DOUBLE_EQ(s.length_v_m, s.length_u_m);
  EXPECT_DOUBLE_EQ(s.sigma_v_m_s, s.sigma_u_m_s);
}

TEST(DrydenScales, HeightIsClippedTo10And1000Feet) {
  const auto low = dryden_low_altitude(0.0, w20_moderate_m_s());
  EXPECT_DOUBLE_EQ(low.length_w_m, 10.0 * kFoot_m);
  const auto high = dryden_low_altitude(2000.0, w20_moderate_m_s());
  EXPECT_DOUBLE_EQ(high.length_w_m, 1000.0 * kFoot_m);
  EXPECT_NEAR(high.length_u_m, 1000.0 * kFoot_m, 1e-9);  // 0.177 + 0.823 = 1
}

TEST(DrydenScales, Hdbk1797TabulatesHalfLengthsForTheSameSpectra) {
  for (double h_ft : {30.0, 200.0, 900.0}) {
    const auto a = dryden_low_altitude(h_ft * kFoot_m, w20_severe_m_s(), DrydenSpec::kMilF8785C);
    const auto b = dryden_low_altitude(h_ft * kFoot_m, w20_severe_m_s(), DrydenSpec::kMilHdbk1797);
    EXPECT_DOUBLE_EQ(b.length_w_m, a.length_w_m / 2.0);
    EXPECT_DOUBLE_EQ(b.length_v_m, a.length_u_m / 2.0);
    EXPECT_DOUBLE_EQ(b.length_u_m, a.length_u_m);
    for (double w : {0.01, 0.1, 1.0, 10.0}) {
      EXPECT_NEAR(dryden_psd_w(b, 67.0, w, DrydenSpec::kMilHdbk1797) / dryden_psd_w(a, 67.0, w, DrydenSpec::kMilF8785C),
                  1.0, 1e-12);
      EXPECT_NEAR(dryden_psd_v(b, 67.0, w, DrydenSpec::kMilHdbk1797) / dryden_psd_v(a, 67.0, w, DrydenSpec::kMilF8785C),
                  1.0, 1e-12);
    }
  }
}

TEST(DrydenScales, EachPsdIntegratesToItsVariance) {
  const auto s = dryden_low_altitude(300.0 * kFoot_m, w20_moderate_m_s());
  const double V = 67.0;
  // ∫₀^∞ Φ dω by the substitution ω = tan θ (θ in [0, π/2)), midpoint rule.
  const auto integral = [&](auto psd) {
    const int n = 200000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double th = (i + 0.5) * (1.5707963267948966 / n);
      const double w = std::tan(th);
      sum += psd(w) * (1.0 + w * w) * (1.5707963267948966 / n);
    }
    return sum;
  };
  const auto spec = DrydenSpec::kMilF8785C;
  EXPECT_NEAR(integral([&](double w) { return dryden_psd_u(s, V, w, spec); }) / (s.sigma_u_m_s * s.sigma_u_m_s), 1.0, 1e-6);
  EXPECT_NEAR(integral([&](double w) { return dryden_psd_w(s, V, w, spec); }) / (s.sigma_w_m_s * s.sigma_w_m_s), 1.0, 1e-6);
}

TEST(DrydenTurbulence, TheSameSeedGivesTheSameGusts) {
  DrydenTurbulence a(DrydenTurbulence::Params{}, 0.05, 42), b(DrydenTurbulence::Params{}, 0.05, 42);
  for (int n = 0; n < 1000; ++n) {
    const auto x = a.step(60.0, 67.0), y = b.step(60.0, 67.0);
    ASSERT_EQ(x.u_m_s, y.u_m_s);
    ASSERT_EQ(x.w_m_s, y.w_m_s);
  }
}

TEST(DrydenTurbulence, AStationaryStartHasTheStationarySigma) {
  // The first sample over many seeds: its variance is σ² from the start.
  const double h = 100.0, V = 67.0;
  const auto s = dryden_low_altitude(h, w20_moderate_m_s());
  double su = 0.0, sw = 0.0;
  const int seeds = 4000;
  for (int k = 0; k < seeds; ++k) {
    DrydenTurbulence t(DrydenTurbulence::Params{}, 0.05, static_cast<std::uint64_t>(k) + 1);
    t.start_stationary(h, V);
    const auto g = t.step(h, V);
    su += g.u_m_s * g.u_m_s;
    sw += g.w_m_s * g.w_m_s;
  }
  EXPECT_NEAR(std::sqrt(su / seeds) / s.sigma_u_m_s, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(sw / seeds) / s.sigma_w_m_s, 1.0, 0.05);
}

TEST(DrydenTurbulence, RefusesAWindOutsideItsRange) {
  DrydenTurbulence::Params p;
  p.w20_m_s = -1.0;
  EXPECT_THROW(p.validate(), ParameterError);
}

// The sampled process at the simulator's step: σ within 3 % and the Welch
// PSD within 10 % of the analytic one, in bands over two decades below
// 30 V / L and a fifth of Nyquist, at three heights.
class DrydenSpectrum : public ::testing::TestWithParam<double> {};

// Under a sanitizer (several times slower) a quarter of the series, whose
// estimate spreads twice as wide: the release build checks the 10 %.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ALS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ALS_SANITIZED 1
#endif
#endif
#ifdef ALS_SANITIZED
constexpr std::size_t kSpectrumSamples = std::size_t{1} << 20;
constexpr double kPsdTolerance = 0.20;
#else
constexpr std::size_t kSpectrumSamples = std::size_t{1} << 22;
constexpr double kPsdTolerance = 0.10;
#endif

TEST_P(DrydenSpectrum, SigmaAndPsdMatchTheAnalyticOnes) {
  const double h = GetParam() * kFoot_m, V = 67.36, dt = 0.05;
  const std::size_t samples = kSpectrumSamples, segment = 8192;
  const auto s = dryden_low_altitude(h, w20_moderate_m_s());
  DrydenTurbulence t(DrydenTurbulence::Params{}, dt, 7 + static_cast<std::uint64_t>(GetParam()));
  t.start_stationary(h, V);
  std::vector<double> u(samples), v(samples), w(samples);
  for (std::size_t n = 0; n < samples; ++n) {
    const auto g = t.step(h, V);
    u[n] = g.u_m_s, v[n] = g.v_m_s, w[n] = g.w_m_s;
  }
  const auto check = [&](const char* name, const std::vector<double>& x, double sigma, double length_m, auto psd) {
    double sum2 = 0.0;
    for (double e : x) sum2 += e * e;
    EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(x.size())) / sigma, 1.0, 0.03) << name;
    const double hi = std::min(30.0 * V / length_m, (3.14159265358979323846 / dt) / 5.0), lo = hi / 100.0;
    const auto measured = welch_psd(x, dt, segment);
    PowerSpectrum expected = measured;
    for (std::size_t k = 0; k < expected.psd.size(); ++k) expected.psd[k] = psd(expected.omega_rad_s[k]);
    const auto m = band_average(measured, lo, hi, 5), e = band_average(expected, lo, hi, 5);
    ASSERT_EQ(m.size(), 10u) << name;
    for (std::size_t b = 0; b < m.size(); ++b)
      EXPECT_NEAR(m[b].psd / e[b].psd, 1.0, kPsdTolerance) << name << " at " << m[b].omega_centre_rad_s << " rad/s";
  };
  const auto spec = DrydenSpec::kMilF8785C;
  check("u", u, s.sigma_u_m_s, s.length_u_m, [&](double om) { return dryden_psd_u(s, V, om, spec); });
  check("v", v, s.sigma_v_m_s, s.length_v_m, [&](double om) { return dryden_psd_v(s, V, om, spec); });
  check("w", w, s.sigma_w_m_s, s.length_w_m, [&](double om) { return dryden_psd_w(s, V, om, spec); });
}

INSTANTIATE_TEST_SUITE_P(ThreeHeights, DrydenSpectrum, ::testing::Values(50.0, 300.0, 1000.0));

TEST(DrydenTurbulence, WithoutTheLateralGustUAndWKeepTheirSigma) {
  // An aircraft with no lateral axis (the longitudinal airframe) forms no
  // vg: three draws a sample instead of five, u and w as specified.
  const double h = 300.0 * kFoot_m, V = 67.36, dt = 0.05;
  const auto s = dryden_low_altitude(h, w20_moderate_m_s());
  DrydenTurbulence::Params p;
  p.lateral = false;
  DrydenTurbulence t(p, dt, 21);
  t.start_stationary(h, V);
  double su = 0.0, sw = 0.0;
  constexpr std::size_t kSamples = std::size_t{1} << 20;
  for (std::size_t n = 0; n < kSamples; ++n) {
    const auto g = t.step(h, V);
    ASSERT_EQ(g.v_m_s, 0.0);
    su += g.u_m_s * g.u_m_s, sw += g.w_m_s * g.w_m_s;
  }
  EXPECT_NEAR(std::sqrt(su / kSamples) / s.sigma_u_m_s, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(sw / kSamples) / s.sigma_w_m_s, 1.0, 0.03);
  AirframeChoice air;
  EXPECT_FALSE(air.dryden().lateral) << "the airframe is longitudinal";
}

}  // namespace
}  // namespace als

#include "als/atmosphere/wind_profile.hpp"

namespace als {
namespace {

TEST(WindProfile, LogarithmicGivesW20At20FeetAndLessBelow) {
  WindProfile::Params p;
  p.kind = WindProfileKind::kLogarithmic;
  p.reference_wind_m_s = 25.0 * kKnot_m_s;
  const WindProfile w(p);
  EXPECT_NEAR(w.headwind_m_s(20.0 * kFoot_m), p.reference_wind_m_s, 1e-12);
  EXPECT_LT(w.headwind_m_s(5.0 * kFoot_m), p.reference_wind_m_s);
  EXPECT_GT(w.headwind_m_s(200.0 * kFoot_m), p.reference_wind_m_s);
  EXPECT_EQ(w.headwind_m_s(0.0), 0.0);
}

TEST(WindProfile, ShearLoses8KnotsPer100FeetBelow200Feet) {
  WindProfile::Params p;
  p.kind = WindProfileKind::kShear;
  p.reference_wind_m_s = 20.0 * kKnot_m_s;
  const WindProfile w(p);
  EXPECT_NEAR(w.headwind_m_s(300.0 * kFoot_m), 20.0 * kKnot_m_s, 1e-12);
  EXPECT_NEAR(w.headwind_m_s(100.0 * kFoot_m), 12.0 * kKnot_m_s, 1e-9);
  EXPECT_NEAR(w.headwind_m_s(0.0), 4.0 * kKnot_m_s, 1e-9);
}

}  // namespace
}  // namespace als
