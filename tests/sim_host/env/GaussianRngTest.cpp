// GaussianRngTest.cpp — the simulator's random source is the published SplitMix64 sequence, reproducible per
// seed, and its normals have the right first two moments (and tails) over 1e5 samples.
#include "sim_host/env/GaussianRng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace auv::sim {
namespace {

constexpr int kSamples = 100000;

TEST(GaussianRng, MatchesTheSplitMix64ReferenceSequence) {
  // First outputs of SplitMix64 seeded with 0 (Vigna's reference splitmix64.c).
  GaussianRng rng(0);
  EXPECT_EQ(rng.nextU64(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(rng.nextU64(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(rng.nextU64(), 0x06C45D188009454FULL);
}

TEST(GaussianRng, SameSeedSameSequenceOtherSeedOtherSequence) {
  GaussianRng a(1234);
  GaussianRng b(1234);
  GaussianRng c(1235);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const Scalar x = a.gaussian();
    EXPECT_EQ(x, b.gaussian());
    differ += x != c.gaussian() ? 1 : 0;
  }
  EXPECT_EQ(differ, 1000);
  a.reseed(1234);
  GaussianRng fresh(1234);
  EXPECT_EQ(a.gaussian(), fresh.gaussian());
}

TEST(GaussianRng, UniformIsInOpenClosedUnitInterval) {
  GaussianRng rng(9);
  Scalar lo = 1.0;
  Scalar hi = 0.0;
  Scalar sum = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Scalar u = rng.uniformOpenClosed();
    ASSERT_GT(u, 0.0);
    ASSERT_LE(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  // Mean 1/2, std of the mean √(1/12/N) ≈ 9.1e-4: 5σ bound.
  EXPECT_NEAR(sum / kSamples, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kSamples));
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
}

TEST(GaussianRng, NormalMomentsAndTailsWithinStatisticalBounds) {
  GaussianRng rng(2024);
  Scalar sum = 0.0;
  Scalar sum_sq = 0.0;
  Scalar sum_4 = 0.0;
  int beyond_2sigma = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Scalar x = rng.gaussian();
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
    beyond_2sigma += std::abs(x) > 2.0 ? 1 : 0;
  }
  const Scalar n = kSamples;
  const Scalar mean = sum / n;
  const Scalar var = sum_sq / n - mean * mean;
  // 5σ bounds: sd(mean) = 1/√N, sd(var) ≈ √(2/N), sd(E[x⁴]) = √(96/N); P(|x| > 2) = 0.0455.
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum_4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  const Scalar p2 = 0.0455003;
  EXPECT_NEAR(beyond_2sigma / n, p2, 5.0 * std::sqrt(p2 * (1.0 - p2) / n));
}

}  // namespace
}  // namespace auv::sim
