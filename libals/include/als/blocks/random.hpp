#pragma once
// The project's random numbers, identical in every process, run and platform.
//
// Uniform stream: xoshiro256** (Blackman & Vigna, 2018), seeded through
// SplitMix64 so that any 64-bit seed, 0 included, gives a good state. Integer
// arithmetic only, so the 64-bit stream is the same everywhere.
//
// Uniform double in [0, 1): the top 53 bits times 2^-53, exact.
//
// Gaussian: Marsaglia's polar method. It needs sqrt (IEEE 754 requires it to be
// correctly rounded, so it is the same everywhere) and a logarithm; the
// logarithm is our own (deterministic_log below, +,-,*,/ only) rather than the
// C library's, whose last bit differs between implementations. The build uses
// -ffp-contract=off so that no fused multiply-add changes a rounding.
//
// std::normal_distribution is not used: its algorithm is left to the standard
// library, so libstdc++ and libc++ give different sequences.

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace als {

//! SplitMix64 (Steele, Lea & Flood 2014): a stateful 64-bit mixer.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  constexpr std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }

 private:
  std::uint64_t state_;
};

//! Derives an independent stream's seed from a master seed and a stream tag,
//! so turbulence and radar noise never share numbers.
constexpr std::uint64_t derive_seed(std::uint64_t master_seed, std::uint64_t stream) noexcept {
  SplitMix64 mix(master_seed ^ (stream * 0xD1B54A32D192ED03ULL));
  return mix.next();
}

//! ln(x) for finite x > 0 with +,-,*,/ only: x = m 2^e with m in [sqrt(1/2),
//! sqrt(2)), ln m = 2 atanh(u), u = (m-1)/(m+1), |u| < 0.1716; 14 terms of the
//! odd series leave a truncation below 1e-22. Accurate to a few ulp.
double deterministic_log(double x) noexcept;

//! deterministic_log of N values side by side, bit for bit lane by lane: the
//! same operations in the same order, written so that they vectorize. The
//! exponent split is done on the bits for normal x (as frexp does).
template <std::size_t N>
void deterministic_log_lanes(const double (&x)[N], double (&out)[N]) noexcept;

class Xoshiro256ss {
 public:
  explicit Xoshiro256ss(std::uint64_t seed = 1) noexcept { reseed(seed); }
  //! Starts from a raw state (not all zero), as the reference implementation does.
  explicit Xoshiro256ss(const std::array<std::uint64_t, 4>& state) noexcept : s_(state) {}

  void reseed(std::uint64_t seed) noexcept {
    SplitMix64 mix(seed);
    for (auto& word : s_) word = mix.next();
    has_spare_ = false;
    spare_ = 0.0;
  }

  std::uint64_t next_u64() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  //! Uniform in [0, 1), 53 random bits.
  double uniform() noexcept {
    return static_cast<double>(next_u64() >> 11U) * 0x1.0p-53;
  }

  //! Standard normal N(0, 1) by the polar method; the second variate of each
  //! accepted pair is kept for the next call.
  double gaussian() noexcept;

  //! out[l] = rngs[l]->gaussian() for every lane, bit for bit, with the
  //! pairs' logarithms computed side by side (deterministic_log_lanes).
  template <std::size_t N>
  friend void gaussian_lanes(const std::array<Xoshiro256ss*, N>& rngs, double (&out)[N]) noexcept;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_{false};
  double spare_{0.0};
};

template <std::size_t N>
void deterministic_log_lanes(const double (&x)[N], double (&out)[N]) noexcept {
  double m[N];
  double exponent[N];
  bool general[N];
  for (std::size_t l = 0; l < N; ++l) {
    const auto bits = std::bit_cast<std::uint64_t>(x[l]);
    const auto biased = static_cast<std::int64_t>((bits >> 52U) & 0x7ffU);
    general[l] = (bits >> 63U) != 0U || biased == 0 || biased == 0x7ff;  // ≤ 0, subnormal, inf, NaN
    // frexp: x = m 2^e with m in [0.5, 1)
    m[l] = std::bit_cast<double>((bits & ~(std::uint64_t{0x7ff} << 52U)) | (std::uint64_t{1022} << 52U));
    exponent[l] = static_cast<double>(biased - 1022);
  }
  constexpr double kSqrtHalf = 0.70710678118654752440;
  for (std::size_t l = 0; l < N; ++l) {
    const bool low = m[l] < kSqrtHalf;
    m[l] = low ? m[l] * 2.0 : m[l];
    exponent[l] = low ? exponent[l] - 1.0 : exponent[l];
  }
  double u[N], u2[N], series[N];
  for (std::size_t l = 0; l < N; ++l) {
    u[l] = (m[l] - 1.0) / (m[l] + 1.0);
    u2[l] = u[l] * u[l];
    series[l] = 0.0;
  }
  for (int k = 13; k >= 1; --k) {
    const double c = 1.0 / (2.0 * k + 1.0);
    for (std::size_t l = 0; l < N; ++l) series[l] = (series[l] + c) * u2[l];
  }
  constexpr double kLn2 = 0.69314718055994530942;
  for (std::size_t l = 0; l < N; ++l) out[l] = exponent[l] * kLn2 + 2.0 * u[l] * (1.0 + series[l]);
  for (std::size_t l = 0; l < N; ++l)
    if (general[l]) out[l] = deterministic_log(x[l]);
}

template <std::size_t N>
void gaussian_lanes(const std::array<Xoshiro256ss*, N>& rngs, double (&out)[N]) noexcept {
  double u[N], v[N], s[N], log_s[N];
  bool pair[N];
  for (std::size_t l = 0; l < N; ++l) {
    auto& r = *rngs[l];
    pair[l] = !r.has_spare_;
    if (!pair[l]) {
      r.has_spare_ = false;
      out[l] = r.spare_;
      s[l] = 0.5;
      continue;
    }
    do {
      u[l] = 2.0 * r.uniform() - 1.0;
      v[l] = 2.0 * r.uniform() - 1.0;
      s[l] = u[l] * u[l] + v[l] * v[l];
    } while (s[l] >= 1.0 || s[l] == 0.0);
  }
  deterministic_log_lanes(s, log_s);
  for (std::size_t l = 0; l < N; ++l) {
    if (!pair[l]) continue;
    const double factor = std::sqrt(-2.0 * log_s[l] / s[l]);
    rngs[l]->spare_ = v[l] * factor;
    rngs[l]->has_spare_ = true;
    out[l] = u[l] * factor;
  }
}

}  // namespace als
