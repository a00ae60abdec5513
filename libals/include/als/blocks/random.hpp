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

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_{false};
  double spare_{0.0};
};

}  // namespace als
