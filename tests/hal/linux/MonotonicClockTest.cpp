// MonotonicClockTest.cpp — the clock never goes backwards, sleepUntil() never wakes before its absolute
// deadline (also when a signal interrupts it), and a passed deadline is reported, not slept on.
// Ordering assertions only: how late a wake-up is is a benchmark question (docs/realtime-and-can.md §9), not
// a test.
#include "hal/linux/MonotonicClock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/time.h>

#include <ctime>

namespace auv::hal::linux_backend {
namespace {

constexpr std::uint64_t kMs = 1'000'000U;

TEST(MonotonicClock, NeverGoesBackwards) {
  MonotonicClock clock;
  std::uint64_t previous = clock.nowNs();
  EXPECT_GT(previous, 0U);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t now = clock.nowNs();
    ASSERT_GE(now, previous) << "at read " << i;
    previous = now;
  }
}

TEST(MonotonicClock, IsClockMonotonic) {
  MonotonicClock clock;
  timespec ts{};
  const std::uint64_t before = clock.nowNs();
  ASSERT_EQ(clock_gettime(CLOCK_MONOTONIC, &ts), 0);
  const std::uint64_t after = clock.nowNs();
  const std::uint64_t reference =
      static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000U + static_cast<std::uint64_t>(ts.tv_nsec);
  EXPECT_LE(before, reference);
  EXPECT_GE(after, reference);
}

TEST(MonotonicClock, SleepsUntilTheAbsoluteDeadline) {
  MonotonicClock clock;
  std::uint64_t deadline = clock.nowNs();
  int slept = 0;
  for (int i = 0; i < 5; ++i) {
    deadline += 20U * kMs;  // next += period, as the loop does
    const SleepResult r = clock.sleepUntil(deadline);
    // On a loaded machine a wake-up may be so late that the next deadline has passed already.
    ASSERT_NE(r, SleepResult::kError);
    slept += r == SleepResult::kOk ? 1 : 0;
    EXPECT_GE(clock.nowNs(), deadline) << "returned before the deadline";
  }
  EXPECT_GT(slept, 0) << "20 ms deadlines ahead must be slept on at least once";
}

TEST(MonotonicClock, PassedDeadlineReturnsAtOnceAndSaysSo) {
  MonotonicClock clock;
  const std::uint64_t now = clock.nowNs();
  EXPECT_EQ(clock.sleepUntil(now - kMs), SleepResult::kAlreadyPast);
  EXPECT_EQ(clock.sleepUntil(0U), SleepResult::kAlreadyPast);
}

extern "C" void onAlarm(int /*signal*/) {}

TEST(MonotonicClock, SignalsDoNotShortenTheSleep) {
  struct sigaction action {};
  action.sa_handler = onAlarm;
  action.sa_flags = 0;  // no SA_RESTART: clock_nanosleep really returns EINTR
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  ASSERT_EQ(sigaction(SIGALRM, &action, &previous), 0);
  // SIGALRM every 5 ms while we sleep 60 ms.
  itimerval timer{};
  timer.it_interval.tv_usec = 5000;
  timer.it_value.tv_usec = 5000;
  ASSERT_EQ(setitimer(ITIMER_REAL, &timer, nullptr), 0);

  MonotonicClock clock;
  const std::uint64_t deadline = clock.nowNs() + 60U * kMs;
  const SleepResult result = clock.sleepUntil(deadline);
  const std::uint64_t woke = clock.nowNs();

  itimerval off{};
  static_cast<void>(setitimer(ITIMER_REAL, &off, nullptr));
  static_cast<void>(sigaction(SIGALRM, &previous, nullptr));

  EXPECT_EQ(result, SleepResult::kOk);
  EXPECT_GE(woke, deadline) << "an interrupted sleep must resume to the same deadline";
  EXPECT_GT(clock.interruptions(), 0U) << "the timer should have interrupted the sleep at least once";
}

}  // namespace
}  // namespace auv::hal::linux_backend
