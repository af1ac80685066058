// MonotonicClock.hpp — hal::Clock on Linux: CLOCK_MONOTONIC and clock_nanosleep(TIMER_ABSTIME).
// CLOCK_MONOTONIC is not stepped by NTP or date(1), so deadlines stay valid; it is also the clock that
// SocketCanPort converts receive timestamps to, so frame times and loop times can be compared directly.
#pragma once

#include <cstdint>

#include "hal/Clock.hpp"

namespace auv::hal::linux_backend {

class MonotonicClock final : public Clock {
 public:
  /// Signals may interrupt the sleep; it is restarted with the same absolute deadline at most this
  /// many times before sleepUntil() gives up with kError (keeps the loop bounded under a signal storm).
  static constexpr std::uint32_t kMaxInterruptions = 1000U;

  [[nodiscard]] std::uint64_t nowNs() const override;
  [[nodiscard]] SleepResult sleepUntil(std::uint64_t deadline_ns) override;

  /// Number of EINTR restarts seen since construction (diagnostics).
  [[nodiscard]] std::uint64_t interruptions() const { return interruptions_; }

 private:
  std::uint64_t interruptions_ = 0U;
};

}  // namespace auv::hal::linux_backend
