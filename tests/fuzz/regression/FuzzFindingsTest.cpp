// FuzzFindingsTest.cpp — regular unit tests for the real bugs the fuzz targets found (docs/fuzzing.md §6),
// each named after the rule it broke. The input that found each one is kept in tests/fuzz/corpus/ as well.
#include <gtest/gtest.h>

#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/Quantize.hpp"
#include "protocol/ThrusterCmdCodec.hpp"

namespace auv::protocol {
namespace {

// fuzz_frames: EscFeedback decoded from raw ±32767 (±3276.7 N, the DBC range ends) re-encoded as kSaturated,
// because 3276.7 · 10 is 32767.000000000004 in doubles; quantize() reported a clamp for a representable
// value.
TEST(FuzzFindings, ARangeEndDecodedFromTheWireReencodesWithoutSaturation) {
  EscFeedbackMsg m;
  m.thrust_N << 3276.7, -3276.7, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  hal::CanFrame f{};
  ASSERT_EQ(EscFeedbackCodec::encode(m, 0U, f), EncodeStatus::kOk);
  EscFeedbackMsg back;
  ASSERT_EQ(EscFeedbackCodec::decode(f, back), DecodeStatus::kOk);
  hal::CanFrame again{};
  EXPECT_EQ(EscFeedbackCodec::encode(back, 0U, again), EncodeStatus::kOk);
  EXPECT_EQ(f.data, again.data);
}

TEST(FuzzFindings, SaturationStartsHalfAnLsbBeyondTheRangeEnd) {
  const FixedPoint& fp = EscFeedbackCodec::kThrust;  // 0.1 N, raw ±32767
  bool saturated = false;
  EXPECT_EQ(quantize(3276.74, fp, saturated), 32767);  // rounds onto the range end: representable
  EXPECT_FALSE(saturated);
  EXPECT_EQ(quantize(-3276.74, fp, saturated), -32767);
  EXPECT_FALSE(saturated);
  EXPECT_EQ(quantize(3276.75, fp, saturated), 32767);  // would round beyond it: clamped
  EXPECT_TRUE(saturated);
  saturated = false;
  EXPECT_EQ(quantize(-3276.76, fp, saturated), -32767);
  EXPECT_TRUE(saturated);
  // The out-of-range marker still starts where the clamp starts: NavState's 50 m/s surge velocity.
  NavStateMsg nav;
  nav.nu(0) = 50.0000006;  // 0.6 LSB beyond the range
  hal::CanFrame marked{};
  EXPECT_EQ(NavStateCodec::encode(nav, 0U, marked, NavStateCodec::Overflow::kMark), EncodeStatus::kSaturated);
  EXPECT_EQ(NavStateCodec::decode(marked, nav), DecodeStatus::kOutOfRange);
}

}  // namespace
}  // namespace auv::protocol
