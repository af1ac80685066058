// SpscRingTest.cpp — the telemetry hand-off ring: FIFO order, refusal and drop counting when full,
// many wrap-arounds, and two-thread stress runs (meant to be run under ThreadSanitizer as well) that
// check every record arrives whole, once, in order, and that popped + dropped = pushed.
// No timed assertions: the threads only yield while waiting.
#include "runtime/SpscRing.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <thread>

namespace {

using auv::runtime::SpscRing;

// A multi-word record so a torn or early read (slot read before the producer finished writing it)
// shows up as an integrity failure even without a sanitizer.
struct Record {
  std::uint64_t seq = 0U;
  std::uint64_t inverted = 0U;  //!< ~seq
  std::uint64_t mixed = 0U;     //!< seq * odd constant
  double seq_as_double = 0.0;
};

constexpr std::uint64_t kMixer = 0x9E3779B97F4A7C15ULL;  // any odd constant (2^64 / golden ratio)

Record makeRecord(std::uint64_t seq) {
  return Record{seq, ~seq, seq * kMixer, static_cast<double>(seq)};
}

bool intact(const Record& r) {
  return r.inverted == ~r.seq && r.mixed == r.seq * kMixer && r.seq_as_double == static_cast<double>(r.seq);
}

static_assert(SpscRing<int, 8>::capacity() == 8U);
static_assert(alignof(SpscRing<int, 8>) >= auv::runtime::kCacheLineBytes,
              "indices must sit on their own lines");
// head line + consumer line + at least one line of slots
static_assert(sizeof(SpscRing<char, 2>) >= 3U * auv::runtime::kCacheLineBytes);

TEST(SpscRing, FreshRingIsEmptyAndPopLeavesOutputUntouched) {
  SpscRing<int, 4> ring;
  EXPECT_EQ(ring.size(), 0U);
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.dropped(), 0U);
  int out = 42;
  EXPECT_FALSE(ring.tryPop(out));
  EXPECT_EQ(out, 42);
}

TEST(SpscRing, PopsInPushOrder) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(ring.tryPush(10 * i));
    EXPECT_EQ(ring.size(), static_cast<std::size_t>(i + 1));
  }
  for (int i = 0; i < 5; ++i) {
    int out = -1;
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, 10 * i);
  }
  int out = -1;
  EXPECT_FALSE(ring.tryPop(out));
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(SpscRing, FullRingRefusesCountsDropsAndKeepsItsContents) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.tryPush(i));
  }
  EXPECT_EQ(ring.size(), 4U);
  EXPECT_FALSE(ring.tryPush(100));
  EXPECT_FALSE(ring.tryPush(101));
  EXPECT_FALSE(ring.tryPush(102));
  EXPECT_EQ(ring.dropped(), 3U);
  EXPECT_EQ(ring.size(), 4U);

  // One slot freed → exactly one more push fits.
  int out = -1;
  ASSERT_TRUE(ring.tryPop(out));
  EXPECT_EQ(out, 0);
  EXPECT_TRUE(ring.tryPush(4));
  EXPECT_FALSE(ring.tryPush(103));
  EXPECT_EQ(ring.dropped(), 4U);

  // The refused values never entered the ring.
  for (int expected = 1; expected <= 4; ++expected) {
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(ring.tryPop(out));
}

TEST(SpscRing, WrapsAroundManyTimesWithVaryingFillLevels) {
  constexpr std::size_t kCap = 4U;
  SpscRing<Record, kCap> ring;
  std::uint64_t next_push = 0U;
  std::uint64_t next_pop = 0U;
  constexpr int kRounds = 10000;  // 10000 rounds × 1..4 records ≈ 6000 trips round a 4-slot ring
  for (int round = 0; round < kRounds; ++round) {
    const std::size_t burst = 1U + static_cast<std::size_t>(round) % kCap;  // 1, 2, 3, 4, 1, …
    for (std::size_t k = 0; k < burst; ++k) {
      ASSERT_TRUE(ring.tryPush(makeRecord(next_push)));
      ++next_push;
    }
    ASSERT_EQ(ring.size(), burst);
    // Leave one record behind on odd rounds so the read position drifts against the write position.
    const std::size_t to_pop = (round % 2 == 1 && burst > 1U) ? burst - 1U : burst;
    for (std::size_t k = 0; k < to_pop; ++k) {
      Record r;
      ASSERT_TRUE(ring.tryPop(r));
      ASSERT_EQ(r.seq, next_pop);
      ASSERT_TRUE(intact(r));
      ++next_pop;
    }
    // Drain what was left so the next burst always fits.
    Record r;
    while (ring.tryPop(r)) {
      ASSERT_EQ(r.seq, next_pop);
      ++next_pop;
    }
  }
  EXPECT_EQ(next_pop, next_push);
  EXPECT_GT(next_push, 1000U * kCap);
  EXPECT_EQ(ring.dropped(), 0U);
}

constexpr std::uint64_t kStressCount = 1'000'000U;

// Consumer side of both stress tests: pops until the producer is done and the ring is drained.
// Checks strictly increasing sequence numbers (no duplicates, no reordering), record integrity and the
// size() bound. With `lossless`, also checks there are no gaps.
struct ConsumerResult {
  std::uint64_t popped = 0U;
  std::uint64_t order_errors = 0U;
  std::uint64_t integrity_errors = 0U;
  std::uint64_t size_errors = 0U;
  std::uint64_t gaps = 0U;  //!< records skipped between consecutive pops (= drops seen by the consumer)
};

template <std::size_t N>
ConsumerResult consumeAll(SpscRing<Record, N>& ring, const std::atomic<bool>& producer_done) {
  ConsumerResult res;
  bool have_last = false;
  std::uint64_t last = 0U;
  const auto take = [&](const Record& r) {
    if (!intact(r)) {
      ++res.integrity_errors;
    }
    if (have_last) {
      if (r.seq <= last) {
        ++res.order_errors;
      } else {
        res.gaps += r.seq - last - 1U;
      }
    } else {
      res.gaps += r.seq;
    }
    have_last = true;
    last = r.seq;
    ++res.popped;
  };
  Record r;
  while (true) {
    if (ring.size() > N) {
      ++res.size_errors;
    }
    if (ring.tryPop(r)) {
      take(r);
      continue;
    }
    if (producer_done.load(std::memory_order_acquire)) {
      while (ring.tryPop(r)) {  // records pushed between the last empty pop and `done`
        take(r);
      }
      break;
    }
    std::this_thread::yield();
  }
  if (have_last) {
    res.gaps += (kStressCount - 1U) - last;  // tail of the sequence that was dropped
  }
  return res;
}

TEST(SpscRingStress, TwoThreadsWithDropsPoppedPlusDroppedEqualsPushed) {
  // Small ring so the producer (which never waits) overruns the consumer now and then.
  SpscRing<Record, 64> ring;  // 64 × 32 B: small enough for the stack
  std::atomic<bool> done{false};
  std::uint64_t refused = 0U;

  std::thread producer([&] {
    for (std::uint64_t seq = 0; seq < kStressCount; ++seq) {
      if (!ring.tryPush(makeRecord(seq))) {
        ++refused;
      }
      if (seq % 256U == 0U) {
        std::this_thread::yield();  // let the consumer run on a busy 2-core machine
      }
    }
    done.store(true, std::memory_order_release);
  });
  const ConsumerResult res = consumeAll(ring, done);
  producer.join();

  EXPECT_EQ(res.order_errors, 0U);
  EXPECT_EQ(res.integrity_errors, 0U);
  EXPECT_EQ(res.size_errors, 0U);
  EXPECT_EQ(ring.dropped(), refused);
  EXPECT_EQ(res.popped + ring.dropped(), kStressCount);
  EXPECT_EQ(res.gaps, ring.dropped());  // every missing sequence number is a counted drop
  EXPECT_GT(res.popped, 0U);
  EXPECT_TRUE(ring.empty());
  std::printf("  popped %llu, dropped %llu\n", static_cast<unsigned long long>(res.popped),
              static_cast<unsigned long long>(ring.dropped()));
}

TEST(SpscRingStress, TwoThreadsProducerRetriesEverySequenceArrivesOnceInOrder) {
  SpscRing<Record, 16> ring;
  std::atomic<bool> done{false};
  std::uint64_t refused = 0U;

  std::thread producer([&] {
    for (std::uint64_t seq = 0; seq < kStressCount; ++seq) {
      const Record r = makeRecord(seq);
      while (!ring.tryPush(r)) {
        ++refused;
        std::this_thread::yield();
      }
    }
    done.store(true, std::memory_order_release);
  });
  const ConsumerResult res = consumeAll(ring, done);
  producer.join();

  EXPECT_EQ(res.order_errors, 0U);
  EXPECT_EQ(res.integrity_errors, 0U);
  EXPECT_EQ(res.size_errors, 0U);
  EXPECT_EQ(res.gaps, 0U);
  EXPECT_EQ(res.popped, kStressCount);
  EXPECT_EQ(ring.dropped(), refused);  // each refused attempt is counted, even when retried
  EXPECT_TRUE(ring.empty());
}

}  // namespace
