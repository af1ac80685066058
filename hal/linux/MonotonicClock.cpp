// MonotonicClock.cpp — CLOCK_MONOTONIC reads and absolute-deadline sleeps with EINTR restarts.
#include "hal/linux/MonotonicClock.hpp"

#include <cerrno>
#include <ctime>

namespace auv::hal::linux_backend {
namespace {

constexpr std::uint64_t kNsPerSecond = 1'000'000'000U;

}  // namespace

std::uint64_t MonotonicClock::nowNs() const {
  timespec ts{};
  // CLOCK_MONOTONIC cannot fail with a valid timespec pointer; a zero result would read as "epoch".
  static_cast<void>(clock_gettime(CLOCK_MONOTONIC, &ts));
  return static_cast<std::uint64_t>(ts.tv_sec) * kNsPerSecond + static_cast<std::uint64_t>(ts.tv_nsec);
}

SleepResult MonotonicClock::sleepUntil(std::uint64_t deadline_ns) {
  if (nowNs() >= deadline_ns) {
    return SleepResult::kAlreadyPast;
  }
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / kNsPerSecond);
  deadline.tv_nsec = static_cast<long>(deadline_ns % kNsPerSecond);
  for (std::uint32_t attempt = 0U; attempt <= kMaxInterruptions; ++attempt) {
    // clock_nanosleep returns the error number instead of setting errno. With TIMER_ABSTIME a restart
    // after EINTR sleeps to the same deadline, so interruptions do not stretch the period.
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    if (rc == 0) {
      return SleepResult::kOk;
    }
    if (rc != EINTR) {
      return SleepResult::kError;
    }
    ++interruptions_;
  }
  return SleepResult::kError;
}

}  // namespace auv::hal::linux_backend
