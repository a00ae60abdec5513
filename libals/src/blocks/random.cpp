#include "als/blocks/random.hpp"

#include <cmath>

namespace als {

double deterministic_log(double x) noexcept {
  if (!(x > 0.0) || !std::isfinite(x)) return std::log(x);  // edge cases: -inf, NaN, inf
  int exponent = 0;
  double m = std::frexp(x, &exponent);  // exact: x = m 2^e, m in [0.5, 1)
  constexpr double kSqrtHalf = 0.70710678118654752440;
  if (m < kSqrtHalf) {
    m *= 2.0;  // exact
    --exponent;
  }
  const double u = (m - 1.0) / (m + 1.0);
  const double u2 = u * u;
  // atanh(u) = u (1 + u²/3 + u⁴/5 + ...), summed from the smallest term up.
  double series = 0.0;
  for (int k = 13; k >= 1; --k) series = (series + 1.0 / (2.0 * k + 1.0)) * u2;
  const double ln_m = 2.0 * u * (1.0 + series);
  constexpr double kLn2 = 0.69314718055994530942;
  return static_cast<double>(exponent) * kLn2 + ln_m;
}

double Xoshiro256ss::gaussian() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * deterministic_log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

}  // namespace als
