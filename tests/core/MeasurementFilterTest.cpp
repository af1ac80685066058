// MeasurementFilterTest.cpp — the navigation low-pass before the law (core/MeasurementFilter.hpp): off is
// the identity, the step response is the exact discretisation of ẏ = ω(x − y), roll and yaw cross ±π
// without a jump, a non-finite sample passes through and does not poison the state.
#include "core/MeasurementFilter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace auv::core {
namespace {

constexpr Scalar kDt = 0.001;  // [s]
constexpr Scalar kPi = std::numbers::pi_v<Scalar>;

Measurement sample(Scalar eta_value, Scalar nu_value) {
  Measurement m;
  m.eta = Vector6::Constant(eta_value);
  m.nu = Vector6::Constant(nu_value);
  return m;
}

TEST(MeasurementFilterTest, WithEveryCutoffZeroItIsTheIdentity) {
  MeasurementFilter f;
  f.init(Vector6::Zero(), Vector6::Zero(), kDt);
  EXPECT_FALSE(f.active());
  for (int k = 0; k < 5; ++k) {
    const Measurement m = sample(0.1 * k, -0.3 * k);
    const Measurement& y = f.apply(m);
    EXPECT_EQ(y.eta, m.eta);
    EXPECT_EQ(y.nu, m.nu);
  }
}

TEST(MeasurementFilterTest, StepResponseIsTheExactFirstOrderDiscretisation) {
  const Scalar w = 40.0;  // [rad/s]
  MeasurementFilter f;
  f.init(Vector6::Constant(w), Vector6::Constant(w), kDt);
  EXPECT_TRUE(f.active());
  EXPECT_EQ(f.apply(sample(0.0, 0.0)).eta, Vector6::Zero());  // the first sample starts the state
  Measurement y;
  constexpr int kSteps = 25;
  for (int k = 1; k <= kSteps; ++k) {
    y = f.apply(sample(1.0, 2.0));
  }
  const Scalar expected = 1.0 - std::exp(-w * kDt * kSteps);  // 0.632 at t = 1/ω
  for (int i = 0; i < kDof; ++i) {
    EXPECT_NEAR(y.eta[i], expected, 1e-12) << i;
    EXPECT_NEAR(y.nu[i], 2.0 * expected, 1e-12) << i;
  }
}

TEST(MeasurementFilterTest, AZeroCutoffPassesThatStateThrough) {
  Vector6 eta_cut = Vector6::Constant(10.0);
  eta_cut[kZ] = 0.0;
  MeasurementFilter f;
  f.init(eta_cut, Vector6::Zero(), kDt);
  static_cast<void>(f.apply(sample(0.0, 0.0)));
  const Measurement& y = f.apply(sample(1.0, 1.0));
  EXPECT_EQ(y.eta[kZ], 1.0);
  EXPECT_EQ(y.nu, Vector6::Ones());
  EXPECT_LT(y.eta[kX], 0.1);
}

TEST(MeasurementFilterTest, YawAndRollCrossPlusMinusPiWithoutAJump) {
  MeasurementFilter f;
  f.init(Vector6::Constant(40.0), Vector6::Zero(), kDt);
  // A steady turn through +π: the measurement wraps from +π to −π, the truth does not jump.
  const Scalar rate = 0.5;  // [rad/s]
  Scalar max_step = 0.0;
  Scalar prev = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Scalar angle = std::remainder(kPi - 0.1 + rate * kDt * k, 2.0 * kPi);
    Measurement m;
    m.eta[kRoll] = angle;
    m.eta[kYaw] = angle;
    const Measurement& y = f.apply(m);
    EXPECT_GT(y.eta[kYaw], -kPi);
    EXPECT_LE(y.eta[kYaw], kPi);
    if (k > 0) {
      // The output wraps too; what must not happen is a step of the angle itself (modulo 2π).
      const Scalar step = std::abs(std::remainder(y.eta[kYaw] - prev, 2.0 * kPi));
      EXPECT_LT(step, 2e-3) << "a jump at k = " << k << " (wrap not handled)";
      max_step = std::max(max_step, step);
    }
    EXPECT_EQ(y.eta[kRoll], y.eta[kYaw]);
    prev = y.eta[kYaw];
  }
  EXPECT_LT(max_step, 2e-3);
}

TEST(MeasurementFilterTest, ANonFiniteSamplePassesThroughAndLeavesTheStateAlone) {
  MeasurementFilter f;
  f.init(Vector6::Constant(40.0), Vector6::Constant(40.0), kDt);
  static_cast<void>(f.apply(sample(0.0, 0.0)));
  const Scalar after_one = f.apply(sample(1.0, 1.0)).eta[kX];
  Measurement bad = sample(1.0, 1.0);
  bad.nu[kY] = std::numeric_limits<Scalar>::quiet_NaN();
  const Measurement& out = f.apply(bad);
  EXPECT_TRUE(std::isnan(out.nu[kY]));  // the law sees it (its non-finite-input fault)
  const Measurement& next = f.apply(sample(1.0, 1.0));
  EXPECT_TRUE(next.eta.allFinite());
  EXPECT_TRUE(next.nu.allFinite());
  const Scalar a = -std::expm1(-40.0 * kDt);
  EXPECT_NEAR(next.eta[kX], after_one + a * (1.0 - after_one), 1e-15);  // as if the NaN never came
}

}  // namespace
}  // namespace auv::core
