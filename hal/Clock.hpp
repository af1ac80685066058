// Clock.hpp — the HAL's time source (docs/protocol.md §1): a monotonic clock in nanoseconds and a sleep to an
// absolute deadline. The loop paces itself with `next += period; sleepUntil(next)`, never with relative
// sleeps, so wake-up errors do not accumulate (docs/realtime-and-can.md §2). Backends: hal/linux
// (CLOCK_MONOTONIC); a simulated clock for offline and lock-step runs can implement the same interface.
#pragma once

#include <cstdint>

namespace auv::hal {

enum class SleepResult : std::int8_t {
  kOk = 1,           //!< slept until the deadline (woke at or after it)
  kAlreadyPast = 0,  //!< the deadline had passed on entry; returned at once (the caller counts an overrun)
  kError = -1,       //!< the clock or the sleep failed; the caller must not assume any time has passed
};

class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;

  /// Monotonic time since an arbitrary epoch [ns]. Never goes backwards. O(1), no allocation.
  [[nodiscard]] virtual std::uint64_t nowNs() const = 0;
  /// Block the calling thread until nowNs() >= deadline_ns. Real-time safe (no allocation, no locks).
  [[nodiscard]] virtual SleepResult sleepUntil(std::uint64_t deadline_ns) = 0;
};

}  // namespace auv::hal
