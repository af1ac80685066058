// SquareWaveTest.cpp — per-DOF square-wave levels: sign(sin) shape, the right-continuous edge convention,
// phase, offset, zero amplitude, clamped periods and per-DOF independence.
#include "core/reference/SquareWave.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace auv::core {
namespace {

SquareWaveParams sixDifferentWaves() {
  SquareWaveParams p;
  p.amplitude << 2.0, 1.5, 1.0, 0.1, 0.2, 0.3;
  p.period_s << 60.0, 80.0, 50.0, 40.0, 70.0, 90.0;
  p.phase_s << 0.0, 5.0, -3.0, 12.5, 0.0, 100.0;
  p.offset << 0.0, -1.0, 10.0, 0.0, 0.05, -0.2;
  return p;
}

TEST(SquareWaveTest, LevelAtTimeZeroIsOffsetPlusAmplitude) {
  SquareWaveParams p;
  p.amplitude = Vector6::Constant(0.7);
  p.offset = Vector6::LinSpaced(-1.0, 1.0);
  p.period_s = Vector6::Constant(10.0);
  SquareWave wave;
  wave.init(p);
  EXPECT_EQ(wave.level(0.0), p.offset + p.amplitude);
}

TEST(SquareWaveTest, EdgesAreRightContinuous) {
  // Period 2 s: +1 on [0, 1), −1 on [1, 2). Exactly representable edge times.
  EXPECT_EQ(SquareWave::unitWave(0.0), 1.0);
  EXPECT_EQ(SquareWave::unitWave(0.5), -1.0);
  EXPECT_EQ(SquareWave::unitWave(std::nextafter(0.5, 0.0)), 1.0);
  EXPECT_EQ(SquareWave::unitWave(1.0), 1.0);
  EXPECT_EQ(SquareWave::unitWave(std::nextafter(1.0, 0.0)), -1.0);
  EXPECT_EQ(SquareWave::unitWave(-0.25), -1.0);  // negative cycles wrap like positive ones
  EXPECT_EQ(SquareWave::unitWave(-0.75), 1.0);
}

TEST(SquareWaveTest, MatchesSignOfSineAwayFromEdgesPerDof) {
  const SquareWaveParams p = sixDifferentWaves();
  SquareWave wave;
  wave.init(p);
  int compared = 0;
  for (int k = 0; k < 40000; ++k) {
    const Scalar t = 0.01 * static_cast<Scalar>(k);
    const Vector6 level = wave.level(t);
    for (int i = 0; i < kDof; ++i) {
      const Scalar s = std::sin(2.0 * std::numbers::pi * (t + p.phase_s(i)) / p.period_s(i));
      if (std::abs(s) < 1e-9) {
        continue;  // on an edge: convention tested separately
      }
      ASSERT_EQ(level(i), p.offset(i) + p.amplitude(i) * (s > 0.0 ? 1.0 : -1.0)) << "dof " << i << " t " << t;
      ++compared;
    }
  }
  EXPECT_GT(compared, 6 * 39000);
}

TEST(SquareWaveTest, PhaseShiftsTheWaveInTime) {
  SquareWaveParams p;
  p.amplitude = Vector6::Ones();
  p.period_s = Vector6::Constant(8.0);
  p.phase_s = Vector6::Constant(3.0);  // t + 3 → edges at t = 1, 5, 9, …
  SquareWave wave;
  wave.init(p);
  EXPECT_EQ(wave.level(0.0)(0), 1.0);
  EXPECT_EQ(wave.level(0.999)(0), 1.0);
  EXPECT_EQ(wave.level(1.0)(0), -1.0);
  EXPECT_EQ(wave.level(4.999)(0), -1.0);
  EXPECT_EQ(wave.level(5.0)(0), 1.0);
}

TEST(SquareWaveTest, ZeroAmplitudeIsTheConstantOffset) {
  SquareWaveParams p = sixDifferentWaves();
  p.amplitude(kY) = 0.0;
  SquareWave wave;
  wave.init(p);
  for (int k = 0; k < 2000; ++k) {
    EXPECT_EQ(wave.level(0.1 * static_cast<Scalar>(k))(kY), p.offset(kY));
  }
}

TEST(SquareWaveTest, NonPositivePeriodIsClampedAndFinite) {
  SquareWaveParams p;
  p.amplitude = Vector6::Ones();
  p.period_s << 0.0, -5.0, std::numeric_limits<Scalar>::quiet_NaN(), 1e-9, 2.0, 3.0;
  SquareWave wave;
  wave.init(p);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(wave.params().period_s(i), kMinSquareWavePeriod_s);
  }
  EXPECT_EQ(wave.params().period_s(4), 2.0);
  for (int k = 0; k < 1000; ++k) {
    const Vector6 level = wave.level(0.000137 * static_cast<Scalar>(k));
    EXPECT_TRUE(level.allFinite());
    EXPECT_EQ(level.cwiseAbs(), Vector6::Ones());
  }
}

TEST(SquareWaveTest, EachDofDependsOnlyOnItsOwnParameters) {
  const SquareWaveParams a = sixDifferentWaves();
  SquareWaveParams b = a;
  b.amplitude(kRoll) = 9.0;
  b.period_s(kRoll) = 3.0;
  b.phase_s(kRoll) = 1.0;
  b.offset(kRoll) = -4.0;
  SquareWave wa;
  SquareWave wb;
  wa.init(a);
  wb.init(b);
  for (int k = 0; k < 5000; ++k) {
    const Scalar t = 0.05 * static_cast<Scalar>(k);
    const Vector6 la = wa.level(t);
    const Vector6 lb = wb.level(t);
    for (int i = 0; i < kDof; ++i) {
      if (i != kRoll) {
        ASSERT_EQ(la(i), lb(i));
      }
    }
  }
}

}  // namespace
}  // namespace auv::core
