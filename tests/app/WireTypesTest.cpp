// WireTypesTest.cpp — the protocol's own vocabulary agrees with the core's: the codec's principal angle gives
// the same bits as core::wrapAngle for every angle the wire can see (and well beyond), so replacing one by
// the other cannot change a NavState frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "core/Kinematics.hpp"
#include "protocol/WireTypes.hpp"

namespace auv {
namespace {

TEST(WireTypes, PrincipalAngleIsBitIdenticalToTheCoresWrapAngle) {
  constexpr double kPi = std::numbers::pi_v<double>;
  for (double a : {0.0, -0.0, kPi, -kPi, 2.0 * kPi, -2.0 * kPi, 3.0 * kPi, -3.0 * kPi, 1e-300, 1e6, -1e6,
                   std::nextafter(kPi, 0.0), std::nextafter(-kPi, 0.0), std::nextafter(kPi, 4.0)}) {
    EXPECT_EQ(protocol::principalAngle(a), core::wrapAngle(a)) << a;
  }
  std::mt19937_64 rng(7U);
  std::uniform_real_distribution<double> wide(-1e3, 1e3);
  for (int i = 0; i < 100000; ++i) {
    const double a = wide(rng);
    ASSERT_EQ(protocol::principalAngle(a), core::wrapAngle(a)) << a;
  }
}

TEST(WireTypes, PrincipalAngleIsInTheHalfOpenInterval) {
  constexpr double kPi = std::numbers::pi_v<double>;
  EXPECT_EQ(protocol::principalAngle(-kPi), kPi);  // −π folds onto +π
  EXPECT_EQ(protocol::principalAngle(kPi), kPi);
  EXPECT_NEAR(protocol::principalAngle(7.0), 7.0 - 2.0 * kPi, 1e-15);
}

}  // namespace
}  // namespace auv
