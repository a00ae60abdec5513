#include "als/atmosphere/dryden_turbulence.hpp"

#include <algorithm>
#include <cmath>

#include "als/blocks/parameter_error.hpp"
#include "als/units.hpp"

namespace als {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kSqrt3 = std::sqrt(3.0);

// The 8785C w form (one-sided, spatial) and the 1797 one, written as each
// document writes it.
double psd_w_8785c(double sigma, double L, double Omega) {
  const double x = L * Omega;
  return sigma * sigma * (L / kPi) * (1.0 + 3.0 * x * x) / ((1.0 + x * x) * (1.0 + x * x));
}
double psd_w_1797(double sigma, double L, double Omega) {
  const double x = L * Omega;
  return sigma * sigma * (2.0 * L / kPi) * (1.0 + 12.0 * x * x) / ((1.0 + 4.0 * x * x) * (1.0 + 4.0 * x * x));
}

// f1(y) = 1 − e^(−y)(1 + y) and f2(y) = 2 − e^(−y)(2 + 2y + y²), e^(−y)
// given: where the closed forms cancel (y < 0.5), their Taylor series
//   f1 = Σ_{k≥2} (−1)^k (k − 1) y^k / k!,  f2 = Σ_{n≥3} (−1)^(n+1) (n − 1)(n − 2) y^n / n!
// by Horner to the 19th and 20th powers (the first term left out is, at
// y = 0.5, below 1e-20 of the sum).
constexpr int kSeriesTerms = 18;
struct SeriesCoefficients {
  double f1[kSeriesTerms], f2[kSeriesTerms];  // of y^(k+2) and y^(k+3)
};
constexpr SeriesCoefficients series_coefficients() {
  SeriesCoefficients c{};
  double fact = 2.0;  // k!
  for (int k = 2; k < kSeriesTerms + 2; ++k) {
    if (k > 2) fact *= k;
    c.f1[k - 2] = ((k % 2 == 0) ? 1.0 : -1.0) * (k - 1) / fact;
  }
  fact = 6.0;
  for (int n = 3; n < kSeriesTerms + 3; ++n) {
    if (n > 3) fact *= n;
    c.f2[n - 3] = ((n % 2 == 1) ? 1.0 : -1.0) * (n - 1) * (n - 2) / fact;
  }
  return c;
}
constexpr SeriesCoefficients kSeries = series_coefficients();

double one_minus_e_1(double y, double e_minus_y) noexcept {
  if (y >= 0.5) return 1.0 - e_minus_y * (1.0 + y);
  double sum = kSeries.f1[kSeriesTerms - 1];
  for (int k = kSeriesTerms - 2; k >= 0; --k) sum = sum * y + kSeries.f1[k];
  return sum * y * y;
}
double two_minus_e_2(double y, double e_minus_y) noexcept {
  if (y >= 0.5) return 2.0 - e_minus_y * (2.0 + 2.0 * y + y * y);
  double sum = kSeries.f2[kSeriesTerms - 1];
  for (int k = kSeriesTerms - 2; k >= 0; --k) sum = sum * y + kSeries.f2[k];
  return sum * y * y * y;
}

}  // namespace

double dryden_form_length_v(const DrydenScales& s, DrydenSpec spec) noexcept {
  return spec == DrydenSpec::kMilHdbk1797 ? 2.0 * s.length_v_m : s.length_v_m;
}
double dryden_form_length_w(const DrydenScales& s, DrydenSpec spec) noexcept {
  return spec == DrydenSpec::kMilHdbk1797 ? 2.0 * s.length_w_m : s.length_w_m;
}

std::string_view to_string(DrydenSpec s) noexcept {
  return s == DrydenSpec::kMilHdbk1797 ? "mil-hdbk-1797" : "mil-f-8785c";
}

double w20_light_m_s() noexcept { return 15.0 * kKnot_m_s; }
double w20_moderate_m_s() noexcept { return 30.0 * kKnot_m_s; }
double w20_severe_m_s() noexcept { return 45.0 * kKnot_m_s; }

DrydenScales dryden_low_altitude(double altitude_m, double w20_m_s, DrydenSpec spec) {
  const double h_ft = std::clamp(altitude_m / kFoot_m, 10.0, 1000.0);
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenScales s{};
  s.sigma_w_m_s = 0.1 * w20_m_s;
  const double k04 = std::pow(k, 0.4);  // and k^1.2 = (k^0.4)³: one power per sample
  s.sigma_u_m_s = s.sigma_w_m_s / k04;
  s.sigma_v_m_s = s.sigma_u_m_s;
  s.length_u_m = h_ft / (k04 * k04 * k04) * kFoot_m;
  s.length_w_m = h_ft * kFoot_m;
  s.length_v_m = s.length_u_m;
  if (spec == DrydenSpec::kMilHdbk1797) {
    s.length_w_m /= 2.0;
    s.length_v_m /= 2.0;
  }
  return s;
}

double dryden_psd_u(const DrydenScales& s, double airspeed_m_s, double omega_rad_s, DrydenSpec) {
  const double Omega = omega_rad_s / airspeed_m_s, L = s.length_u_m;
  const double x = L * Omega;
  return s.sigma_u_m_s * s.sigma_u_m_s * (2.0 * L / kPi) / (1.0 + x * x) / airspeed_m_s;
}
double dryden_psd_v(const DrydenScales& s, double airspeed_m_s, double omega_rad_s, DrydenSpec spec) {
  const double Omega = omega_rad_s / airspeed_m_s;
  const double phi = spec == DrydenSpec::kMilHdbk1797 ? psd_w_1797(s.sigma_v_m_s, s.length_v_m, Omega)
                                                      : psd_w_8785c(s.sigma_v_m_s, s.length_v_m, Omega);
  return phi / airspeed_m_s;
}
double dryden_psd_w(const DrydenScales& s, double airspeed_m_s, double omega_rad_s, DrydenSpec spec) {
  const double Omega = omega_rad_s / airspeed_m_s;
  const double phi = spec == DrydenSpec::kMilHdbk1797 ? psd_w_1797(s.sigma_w_m_s, s.length_w_m, Omega)
                                                      : psd_w_8785c(s.sigma_w_m_s, s.length_w_m, Omega);
  return phi / airspeed_m_s;
}

void DrydenTurbulenceParams::validate() const { require_closed("w20_m_s", w20_m_s, 0.0, 50.0); }

DrydenTurbulence::DrydenTurbulence(const Params& params, double dt_s, std::uint64_t seed)
    : params_((params.validate(), params)), dt_s_(dt_s), rng_(seed) {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
}

void DrydenTurbulence::reset(std::uint64_t seed) noexcept {
  rng_.reseed(seed);
  xu_ = 0.0;
  v_ = {};
  w_ = {};
  gust_ = {};
}

void DrydenTurbulence::start_stationary(double altitude_m, double airspeed_m_s) noexcept {
  const auto s = dryden_low_altitude(altitude_m, params_.w20_m_s, params_.spec);
  // P∞: var x = 1 / (2a) (first order); [[1/(2a), 1/(4a)], [1/(4a), 1/(4a)]] (second).
  xu_ = rng_.gaussian() / std::sqrt(2.0 * airspeed_m_s / s.length_u_m);
  const auto draw_second = [&](SecondOrder& st, double a) {
    const double l11 = std::sqrt(1.0 / (2.0 * a)), l21 = (1.0 / (4.0 * a)) / l11;
    const double l22 = std::sqrt(std::max(0.0, 1.0 / (4.0 * a) - l21 * l21));
    const double g1 = rng_.gaussian(), g2 = rng_.gaussian();
    st.x1 = l11 * g1;
    st.x2 = l21 * g1 + l22 * g2;
  };
  if (params_.lateral) draw_second(v_, airspeed_m_s / dryden_form_length_v(s, params_.spec));
  draw_second(w_, airspeed_m_s / dryden_form_length_w(s, params_.spec));
}

double DrydenTurbulence::step_first(double& x, double a) noexcept {
  //   x(n+1) = e^(−aΔt) x(n) + √((1 − e^(−2aΔt)) / (2a)) g
  // with m = e^(−aΔt) − 1 (no cancellation): e = 1 + m, 1 − e² = −m (2 + m).
  const double m = std::expm1(-a * dt_s_), e = 1.0 + m;
  x = e * x + std::sqrt(-m * (2.0 + m) / (2.0 * a)) * rng_.gaussian();
  return x;
}

double DrydenTurbulence::step_second(SecondOrder& s, double a) noexcept {
  //   x(n+1) = e^(−aT) [[1, 0], [aT, 1]] x(n) + L g,  L Lᵀ = Qd
  //   Qd = [[I0, a I1], [a I1, a² I2]],  I_k = ∫₀^T s^k e^(−2as) ds
  //   I0 = (1 − e²) / (2a),  I1 = f1(2aT) / (4a²),  I2 = f2(2aT) / (8a³),  e = e^(−aT)
  const double T = dt_s_, y = 2.0 * a * T;
  const double m = std::expm1(-a * T), e = 1.0 + m;
  const double i0 = -m * (2.0 + m) / (2.0 * a);
  const double i1 = one_minus_e_1(y, e * e) / (4.0 * a * a);
  const double i2 = two_minus_e_2(y, e * e) / (8.0 * a * a * a);
  const double q11 = i0, q12 = a * i1, q22 = a * a * i2;
  const double l11 = std::sqrt(q11), l21 = q12 / l11, l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
  const double g1 = rng_.gaussian(), g2 = rng_.gaussian();
  const double x1 = e * s.x1;
  const double x2 = e * (a * T * s.x1 + s.x2);
  s.x1 = x1 + l11 * g1;
  s.x2 = x2 + l21 * g1 + l22 * g2;
  return kSqrt3 * s.x1 + (1.0 - kSqrt3) * s.x2;
}

Gust DrydenTurbulence::step(double altitude_m, double airspeed_m_s) noexcept {
  const auto s = dryden_low_altitude(altitude_m, params_.w20_m_s, params_.spec);
  const double V = airspeed_m_s;
  const double au = V / s.length_u_m;
  const double aw = V / dryden_form_length_w(s, params_.spec);
  gust_.u_m_s = s.sigma_u_m_s * std::sqrt(2.0 * au) * step_first(xu_, au);
  if (params_.lateral) {
    const double av = V / dryden_form_length_v(s, params_.spec);
    gust_.v_m_s = s.sigma_v_m_s * std::sqrt(av) * step_second(v_, av);
  }
  gust_.w_m_s = s.sigma_w_m_s * std::sqrt(aw) * step_second(w_, aw);
  return gust_;
}

}  // namespace als
