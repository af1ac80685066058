// NavStateMarkTest.cpp — NavStateCodec's Overflow::kMark (the simulator's honest encoder, SimNode::publish):
// a value beyond its DBC range is written one LSB beyond the range, so decode() rejects the frame as
// kOutOfRange and a receive channel counts it, where kClamp would deliver a plausible, wrong value.
#include <gtest/gtest.h>

#include "protocol/NavStateCodec.hpp"
#include "protocol/RxChannel.hpp"

namespace auv::protocol {
namespace {

NavStateMsg sample() {
  NavStateMsg m;
  m.tick = 7U;
  m.eta << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;
  m.nu << 0.5, 0.0, 0.0, 0.0, 0.0, 0.0;
  return m;
}

TEST(NavStateMark, InRangeSamplesEncodeTheSameBytesEitherWay) {
  hal::CanFrame a{};
  hal::CanFrame b{};
  ASSERT_EQ(NavStateCodec::encode(sample(), 3U, a), EncodeStatus::kOk);
  ASSERT_EQ(NavStateCodec::encode(sample(), 3U, b, NavStateCodec::Overflow::kMark), EncodeStatus::kOk);
  EXPECT_EQ(a.len, b.len);
  for (std::size_t i = 0; i < a.len; ++i) {
    EXPECT_EQ(a.data[i], b.data[i]) << i;
  }
}

TEST(NavStateMark, AValueBeyondTheRangeIsRejectedNotClamped) {
  struct Case {
    int index;
    double value;
  };
  const Case cases[] = {{6, -175.0}, {6, 50.5}, {8, 60.0}, {0, 1.5e5},
                        {2, -2e5},   {4, 1.6},  {4, -1.6}, {11, 21.0}};
  for (const Case& c : cases) {
    NavStateMsg m = sample();
    if (c.index < 6) {
      m.eta(c.index) = c.value;
    } else {
      m.nu(c.index - 6) = c.value;
    }
    hal::CanFrame clamped{};
    ASSERT_EQ(NavStateCodec::encode(m, 1U, clamped), EncodeStatus::kSaturated);
    NavStateMsg seen;
    ASSERT_EQ(NavStateCodec::decode(clamped, seen), DecodeStatus::kOk) << "the old way: a plausible value";
    hal::CanFrame marked{};
    ASSERT_EQ(NavStateCodec::encode(m, 1U, marked, NavStateCodec::Overflow::kMark), EncodeStatus::kSaturated);
    EXPECT_EQ(NavStateCodec::decode(marked, seen), DecodeStatus::kOutOfRange) << c.index << " " << c.value;
    RxChannel<NavStateCodec> rx(20'000'000U);
    EXPECT_EQ(rx.onFrame(marked, 0U), RxResult::kOutOfRange);
    EXPECT_EQ(rx.counters().out_of_range, 1U);
    EXPECT_FALSE(rx.hasData());
  }
}

}  // namespace
}  // namespace auv::protocol
