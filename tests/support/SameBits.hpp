// SameBits.hpp — the bit-for-bit comparison the "same bits" tests share: every coefficient of two Eigen
// objects the same double (−0 ≠ +0 and a NaN equals the same NaN, unlike ==). Usable in
// ASSERT_TRUE/EXPECT_TRUE; a failure names the first coefficient that differs.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <bit>
#include <cstdint>

namespace auv::test {

template <typename M>
::testing::AssertionResult sameBits(const M& a, const M& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a.data()[i]) != std::bit_cast<std::uint64_t>(b.data()[i])) {
      return ::testing::AssertionFailure()
             << "coefficient " << i << ": " << a.data()[i] << " vs " << b.data()[i];
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace auv::test
