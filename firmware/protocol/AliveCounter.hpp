// AliveCounter.hpp — transmit side of the E2E alive counter: one per transmitted frame type, yields
// 0, 1, …, 15, 0, … (4 bits, AUTOSAR E2E profile 1). O(1), no heap.
#pragma once

#include <cstdint>

#include "protocol/E2eProtection.hpp"

namespace auv::protocol {

class AliveCounter {
 public:
  /// The counter for the frame about to be sent; advances for the next one.
  [[nodiscard]] std::uint8_t next() {
    const std::uint8_t c = value_;
    value_ = static_cast<std::uint8_t>((value_ + 1U) & kAliveCounterMask);
    return c;
  }
  [[nodiscard]] std::uint8_t peek() const { return value_; }

 private:
  std::uint8_t value_ = 0U;
};

}  // namespace auv::protocol
