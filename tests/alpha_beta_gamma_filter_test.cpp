// The α-β-γ filter of eqs 2–6: the first samples by hand, exact tracking of
// a constant and a ramp, the steady lag on a parabola in closed form, and
// the variance reduction on white noise against a Lyapunov computation.

#include "als/blocks/alpha_beta_gamma_filter.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "paper_period.hpp"

#include "als/blocks/parameter_error.hpp"
#include "als/blocks/random.hpp"

namespace als {
namespace {

using test::kDt;

TEST(AlphaBetaGammaFilter, FirstTwoSamplesFollowEqs2To6) {
  const AlphaBetaGammaFilter::Params p{0.6, 0.05, 0.01};
  AlphaBetaGammaFilter f(p, kDt);
  // n = 0 from a zero start, e = 2.
  auto s = f.step(2.0);
  EXPECT_DOUBLE_EQ(s.ze_m, 0.6 * 2.0);                       // eq 3, zp = 0
  EXPECT_DOUBLE_EQ(s.ze_rate_m_s, 0.05 * 2.0 / kDt);         // eq 4
  EXPECT_DOUBLE_EQ(s.zstar_m_s2, 0.01 * (2.0 / kDt * 0.05) / kDt);  // eq 5
  EXPECT_DOUBLE_EQ(s.ze_acc_m_s2, 0.01 * s.zstar_m_s2);     // eq 6
  const auto s0 = s;
  // n = 1, e = 3.
  s = f.step(3.0);
  const double zp = s0.ze_m + kDt * s0.ze_rate_m_s;                                   // eq 2
  EXPECT_NEAR(s.ze_m, 0.4 * zp + 0.6 * 3.0, 1e-12);                                    // eq 3
  const double rate = 0.95 * s0.ze_rate_m_s + 0.05 * (3.0 - s0.ze_m) / kDt;            // eq 4
  EXPECT_NEAR(s.ze_rate_m_s, rate, 1e-12);
  const double zstar = 0.99 * s0.zstar_m_s2 + 0.01 * (rate - s0.ze_rate_m_s) / kDt;    // eq 5
  EXPECT_NEAR(s.zstar_m_s2, zstar, 1e-12);
  EXPECT_NEAR(s.ze_acc_m_s2, s0.ze_acc_m_s2 + 0.01 * (zstar - s0.zstar_m_s2), 1e-12);  // eq 6
  EXPECT_NEAR(f.predicted_error_m(), s.ze_m + kDt * s.ze_rate_m_s, 1e-15);
}

TEST(AlphaBetaGammaFilter, TracksAConstantExactly) {
  AlphaBetaGammaFilter f;
  for (int n = 0; n < 4000; ++n) f.step(1.5);
  EXPECT_NEAR(f.state().ze_m, 1.5, 1e-12);
  EXPECT_NEAR(f.state().ze_rate_m_s, 0.0, 1e-12);
  EXPECT_NEAR(f.state().ze_acc_m_s2, 0.0, 1e-12);
}

TEST(AlphaBetaGammaFilter, TracksARampExactly) {
  // e(n) = v n Δt: in the steady state ze = e and że = v with no lag.
  AlphaBetaGammaFilter f;
  constexpr double v = 2.0;
  for (int n = 0; n < 6000; ++n) f.step(v * n * kDt);
  const double e_last = v * 5999 * kDt;
  EXPECT_NEAR(f.state().ze_m, e_last, 1e-9);
  EXPECT_NEAR(f.state().ze_rate_m_s, v, 1e-9);
  EXPECT_NEAR(f.state().zstar_m_s2, 0.0, 1e-9);
}

TEST(AlphaBetaGammaFilter, SettlesOnAParabolaWithTheClosedFormLag) {
  // e(n) = a t²/2: ze(n) = e(n) − L with L = (1 − α) a Δt² / β (solve eqs
  // 2–4 for a constant lag), z* → a, and z̈e = γ z* → γ a (eq 6).
  const AlphaBetaGammaFilter::Params p;
  AlphaBetaGammaFilter f(p, kDt);
  constexpr double a = 0.8;
  double e = 0.0;
  for (int n = 0; n < 40000; ++n) {
    const double t = n * kDt;
    e = 0.5 * a * t * t;
    f.step(e);
  }
  const double lag = (1.0 - p.alpha) * a * kDt * kDt / p.beta;
  EXPECT_NEAR(e - f.state().ze_m, lag, 1e-6 * lag + 1e-7);
  EXPECT_NEAR(f.state().zstar_m_s2, a, 1e-6);
  EXPECT_NEAR(f.state().ze_acc_m_s2, p.gamma * a, 1e-8);
}

TEST(AlphaBetaGammaFilter, ReducesWhiteNoiseVarianceAsTheLyapunovEquationSays) {
  // ze and że obey s(n) = A s(n−1) + B e(n) with
  //   A = [[1−α, (1−α)Δt], [−β/Δt, 1−β]],  B = [α, β/Δt]   (eqs 2–4),
  // so for white e of unit variance var(ze) = P₀₀ where P = A P Aᵀ + B Bᵀ.
  const AlphaBetaGammaFilter::Params p;
  Eigen::Matrix2d A;
  A << 1 - p.alpha, (1 - p.alpha) * kDt, -p.beta / kDt, 1 - p.beta;
  Eigen::Vector2d B(p.alpha, p.beta / kDt);
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 20000; ++i) P = A * P * A.transpose() + B * B.transpose();
  const double vrf_ze = P(0, 0);
  const double vrf_rate = P(1, 1);
  ASSERT_GT(vrf_ze, 0.1);
  ASSERT_LT(vrf_ze, 1.0);

  AlphaBetaGammaFilter f(p, kDt);
  Xoshiro256ss rng(2024);
  constexpr int kWarmup = 2000, kN = 800000;
  double s2 = 0.0, r2 = 0.0;
  for (int n = 0; n < kWarmup + kN; ++n) {
    const auto& s = f.step(rng.gaussian());
    if (n >= kWarmup) {
      s2 += s.ze_m * s.ze_m;
      r2 += s.ze_rate_m_s * s.ze_rate_m_s;
    }
  }
  // ze decorrelates within ~1/β ≈ 30 samples: relative standard error of the
  // sample variance about sqrt(2·30/N) ≈ 0.9 %; 4 % is over 4 sigma.
  EXPECT_NEAR(s2 / kN / vrf_ze, 1.0, 0.04);
  EXPECT_NEAR(r2 / kN / vrf_rate, 1.0, 0.04);
}

TEST(AlphaBetaGammaFilter, ResetRestoresAState) {
  AlphaBetaGammaFilter f;
  f.step(1.0);
  f.step(1.2);
  const auto snapshot = f.state();
  const auto next = f.step(0.7);
  f.reset(snapshot);
  EXPECT_EQ(f.step(0.7), next);
  f.reset();
  EXPECT_EQ(f.state(), AlphaBetaGammaFilter::State{});
}

TEST(AlphaBetaGammaFilter, RejectsBadGains) {
  for (double alpha : {0.0, 2.0, -0.1, std::nan("")}) {
    AlphaBetaGammaFilter::Params p;
    p.alpha = alpha;
    EXPECT_THROW(p.validate(), ParameterError) << alpha;
  }
  AlphaBetaGammaFilter::Params p;
  p.beta = 0.0;
  EXPECT_THROW(p.validate(), ParameterError);
}

}  // namespace
}  // namespace als
