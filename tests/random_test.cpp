// The generator behind every disturbance: the published reference outputs
// of SplitMix64 and xoshiro256**, the deterministic logarithm, and the
// gaussian's moments.

#include "als/blocks/random.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace als {
namespace {

TEST(SplitMix64, MatchesReferenceOutputForSeedZero) {
  SplitMix64 mix(0);
  EXPECT_EQ(mix.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(mix.next(), 0x6E789E6AA1B965F4ULL);
}

TEST(Xoshiro256ss, MatchesReferenceOutputFromState1234) {
  Xoshiro256ss rng(std::array<std::uint64_t, 4>{1, 2, 3, 4});
  EXPECT_EQ(rng.next_u64(), 11520ULL);
  EXPECT_EQ(rng.next_u64(), 0ULL);
  EXPECT_EQ(rng.next_u64(), 1509978240ULL);
  EXPECT_EQ(rng.next_u64(), 1215971899390074240ULL);
}

TEST(Xoshiro256ss, UniformIsInUnitIntervalWithMeanHalf) {
  Xoshiro256ss rng(7);
  double sum = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Standard error of the mean: sqrt(1/12 / N) = 6.5e-4; 5 sigma.
  EXPECT_NEAR(sum / kN, 0.5, 3.3e-3);
}

TEST(DeterministicLog, AgreesWithTheCLibraryToAFewUlp) {
  for (double x : {1e-300, 1e-10, 0.001, 0.3, 0.5, 0.70710678118654752, 0.9999999, 1.0, 1.0000001, 2.0, 10.0,
                   12345.678, 1e300}) {
    const double ref = std::log(x);
    const double tol = 4.0 * std::abs(std::nextafter(ref, 2.0 * ref + 1.0) - ref) + 1e-300;
    EXPECT_NEAR(deterministic_log(x), ref, tol) << "x = " << x;
  }
  Xoshiro256ss rng(3);
  for (int i = 0; i < 10000; ++i) {
    const double x = rng.uniform() + 1e-12;
    EXPECT_NEAR(deterministic_log(x), std::log(x), 1e-15 * std::max(1.0, std::abs(std::log(x))));
  }
}

TEST(Xoshiro256ss, GaussianHasUnitVarianceAndZeroMean) {
  Xoshiro256ss rng(11);
  constexpr int kN = 400000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double g = rng.gaussian();
    sum += g;
    sum2 += g * g;
    sum4 += g * g * g * g;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  // Standard errors: mean 1/sqrt(N) = 1.6e-3, variance sqrt(2/N) = 2.2e-3; 5 sigma.
  EXPECT_NEAR(mean, 0.0, 8e-3);
  EXPECT_NEAR(var, 1.0, 1.1e-2);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.06);  // kurtosis of a normal
}

TEST(Xoshiro256ss, SameSeedSameSequenceOtherSeedOther) {
  Xoshiro256ss a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double ga = a.gaussian();
    EXPECT_EQ(ga, b.gaussian());
    differs = differs || ga != c.gaussian();
  }
  EXPECT_TRUE(differs);
}

TEST(Xoshiro256ss, GaussianStreamIsPinned) {
  // Pinned once on x86-64 glibc; every platform must give these doubles
  // exactly (integer stream, exact conversions, sqrt, our own logarithm).
  Xoshiro256ss rng(1);
  std::vector<double> got;
  for (int i = 0; i < 4; ++i) got.push_back(rng.gaussian());
  const std::vector<double> pinned = {0x1.e267c87ac62ebp+0, 0x1.84abd879d0e18p-3, 0x1.4d55c9633557cp+0, -0x1.e8d0b0399ee9cp+0};
  EXPECT_EQ(got, pinned);
}

TEST(DeriveSeed, StreamsDifferAndAreStable) {
  EXPECT_NE(derive_seed(1, 1), derive_seed(1, 2));
  EXPECT_NE(derive_seed(1, 1), derive_seed(2, 1));
  EXPECT_EQ(derive_seed(5, 1), derive_seed(5, 1));
}

}  // namespace
}  // namespace als
