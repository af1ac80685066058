// FrameRing.hpp — fixed-capacity FIFO of CAN frames: the receive queue of an in-process bus port.
// Storage is a member array (no heap); push on full and pop on empty fail instead of overwriting.
// O(1) per operation. Not thread-safe (single-threaded offline runner).
#pragma once

#include <array>
#include <cstddef>

#include "hal/CanFrame.hpp"

namespace auv::hal {

template <std::size_t kCapacity>
class FrameRing {
  static_assert(kCapacity > 0U, "a ring needs room for one frame");

 public:
  /// Append; false (nothing stored) when full.
  [[nodiscard]] bool push(const CanFrame& frame) {
    if (count_ == kCapacity) {
      return false;
    }
    slots_[(head_ + count_) % kCapacity] = frame;
    ++count_;
    return true;
  }

  /// Remove the oldest; false when empty.
  [[nodiscard]] bool pop(CanFrame& frame) {
    if (count_ == 0U) {
      return false;
    }
    frame = slots_[head_];
    head_ = (head_ + 1U) % kCapacity;
    --count_;
    return true;
  }

  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool full() const { return count_ == kCapacity; }
  [[nodiscard]] static constexpr std::size_t capacity() { return kCapacity; }
  void clear() {
    head_ = 0U;
    count_ = 0U;
  }

 private:
  std::array<CanFrame, kCapacity> slots_{};
  std::size_t head_ = 0U;
  std::size_t count_ = 0U;
};

}  // namespace auv::hal
