// PortableExpTest.cpp — the NN's own exp and logistic (firmware/core/nn/PortableExp.hpp): the error bound
// its comment states, against long-double exp, and the behaviour at and beyond the clamp.
#include "core/nn/PortableExp.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace auv::core {
namespace {

/// |y − exp(x)| in units in the last place of exp(x) rounded to double, exp from long double.
double ulpError(double x, double y) {
  const long double ref = std::exp(static_cast<long double>(x));
  const double ref_d = static_cast<double>(ref);
  const double ulp = std::nextafter(ref_d, std::numeric_limits<double>::infinity()) - ref_d;
  return static_cast<double>(std::fabs(static_cast<long double>(y) - ref) / static_cast<long double>(ulp));
}

double maxUlpOver(double lo, double hi, int samples, std::uint32_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> dist(lo, hi);
  double worst = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double x = dist(gen);
    worst = std::max(worst, ulpError(x, portableExp(x)));
  }
  return worst;
}

TEST(PortableExpTest, WithinTwoUlpOfTheCorrectlyRoundedValueOverTheWholeRange) {
  // The NN's pre-activations live in a few tens; the whole range is checked too. The reference is long
  // double (x86-64: 64-bit mantissa; aarch64: 113-bit; 32-bit ARM: double, where the bound still holds
  // since glibc's exp is within 1 ulp).
  const double near = maxUlpOver(-50.0, 50.0, 100'000, 1U);
  const double whole = maxUlpOver(kExpArgMin, kExpArgMax, 100'000, 2U);
  const double tiny = maxUlpOver(-1e-3, 1e-3, 20'000, 3U);
  RecordProperty("max_ulp_near", std::to_string(near));
  RecordProperty("max_ulp_whole", std::to_string(whole));
  EXPECT_LE(near, 2.0);
  EXPECT_LE(whole, 2.0);
  EXPECT_LE(tiny, 2.0);
  // The reduction's boundaries (x = (k + ½)·ln 2) and the integers, where n changes or r is largest.
  double worst = 0.0;
  for (int k = -1000; k <= 1000; ++k) {
    for (const double x : {(k + 0.5) * 0.6931471805599453, static_cast<double>(k) * 0.7}) {
      if (x >= kExpArgMin && x <= kExpArgMax) {
        worst = std::max(worst, ulpError(x, portableExp(x)));
      }
    }
  }
  EXPECT_LE(worst, 2.0);
}

TEST(PortableExpTest, ExactWhereExpIsExactAndClampedBeyondTheRange) {
  EXPECT_EQ(portableExp(0.0), 1.0);
  EXPECT_EQ(portableExp(-0.0), 1.0);
  EXPECT_EQ(portableExp(-1e6), portableExp(kExpArgMin));
  EXPECT_EQ(portableExp(1e6), portableExp(kExpArgMax));
  EXPECT_EQ(portableExp(-std::numeric_limits<double>::infinity()), portableExp(kExpArgMin));
  EXPECT_EQ(portableExp(std::numeric_limits<double>::infinity()), portableExp(kExpArgMax));
  EXPECT_TRUE(std::isfinite(portableExp(kExpArgMax)));
  EXPECT_GT(portableExp(kExpArgMin), 0.0);
  EXPECT_TRUE(std::isnormal(portableExp(kExpArgMin)));
  EXPECT_TRUE(std::isnan(portableExp(std::numeric_limits<double>::quiet_NaN())));
}

TEST(PortableExpTest, LogisticIsHalfAtZeroBoundedAndSymmetric) {
  constexpr int kN = 8;
  const std::array<double, kN> z{0.0, 1.0, -1.0, 12.5, -12.5, 800.0, -800.0, 36.0};
  std::array<double, kN> s{};
  portableLogistic<kN>(z.data(), s.data());
  EXPECT_EQ(s[0], 0.5);
  for (int i = 0; i < kN; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_GT(s[k], 0.0) << z[k];
    EXPECT_LE(s[k], 1.0) << z[k];
    EXPECT_NEAR(s[k], 1.0 / (1.0 + std::exp(-z[k])), 4e-16) << z[k];
  }
  EXPECT_NEAR(s[1] + s[2], 1.0, 2e-16);
  EXPECT_NEAR(s[3] + s[4], 1.0, 2e-16);
  EXPECT_EQ(s[5], 1.0);
  EXPECT_LT(s[6], 1e-300);  // libm gives 0 here; the clamp gives 1/(1 + e^709) ≈ 1.2e-308
}

}  // namespace
}  // namespace auv::core
