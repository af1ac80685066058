// LoopTimerTest.cpp — free-running pacing: deadlines are absolute (no drift from late wake-ups), a deadline
// already passed is skipped and counted once, never run twice to catch up.
#include <gtest/gtest.h>

#include "runtime/LoopTimer.hpp"

namespace auv::runtime {
namespace {

constexpr std::uint64_t kP = 1'000'000U;  // 1 ms [ns]

TEST(LoopTimer, DeadlinesStayOnTheGridWhateverTheWakeUpError) {
  LoopTimer t(5 * kP, kP);
  EXPECT_EQ(t.deadline(), 6 * kP);
  // Each iteration ends 0.9 ms after its deadline: late, but inside the period.
  for (std::uint64_t k = 6; k < 1006; ++k) {
    ASSERT_EQ(t.deadline(), k * kP);
    EXPECT_EQ(t.advance(k * kP + 900'000U), 0U);
  }
  EXPECT_EQ(t.deadline(), 1006 * kP) << "no accumulated drift after 1000 late periods";
  EXPECT_EQ(t.overruns(), 0U);
}

TEST(LoopTimer, APassedDeadlineIsSkippedAndCounted) {
  LoopTimer t(0, kP);
  EXPECT_EQ(t.advance(kP + 1'500'000U), 1U) << "ended at 2.5 ms: the 2 ms deadline is gone";
  EXPECT_EQ(t.deadline(), 3 * kP);
  EXPECT_EQ(t.advance(3 * kP + 4 * kP), 4U) << "ended at 7 ms: 4, 5, 6, 7 ms skipped";
  EXPECT_EQ(t.deadline(), 8 * kP);
  EXPECT_EQ(t.overruns(), 5U);
}

TEST(LoopTimer, EndingExactlyOnTheNextDeadlineSkipsIt) {
  LoopTimer t(0, kP);
  EXPECT_EQ(t.advance(2 * kP), 1U);
  EXPECT_EQ(t.deadline(), 3 * kP);
}

}  // namespace
}  // namespace auv::runtime
