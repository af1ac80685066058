// NnInertiaScaleTest.cpp — the per-DOF inertia scale S of NnParams.hpp: τ_η = S·(f̂ + Kv r + robust r), with
// the tuning laws untouched (they act on r), so S = 1 is the paper literally and S only rescales the output.
#include <gtest/gtest.h>

#include "core/nn/NnController.hpp"

namespace auv::core {
namespace {

struct Sample {
  ReferenceSample ref;
  Measurement meas;
};

Sample sampleAt(int k) {
  Sample s;
  const Scalar t = 0.001 * static_cast<Scalar>(k);
  s.ref.eta_d << 1.0 + 0.1 * t, -0.5, 2.0, 0.05, -0.02, 0.3;
  s.ref.eta_d_dot << 0.1, 0.0, 0.0, 0.0, 0.0, 0.01;
  s.meas.eta << 0.9, -0.45, 2.1, 0.0, 0.01, 0.25;
  s.meas.nu << 0.05, 0.01, -0.02, 0.001, 0.0, 0.02;
  return s;
}

TEST(NnInertiaScaleTest, ScalesTheEarthFixedWrenchPerDofAndLeavesLearningUnchanged) {
  NnControllerParams p{};
  NnController unit;
  unit.init(p);
  p.inertia_scale << 600.0, 900.0, 2400.0, 400.0, 5000.0, 2000.0;
  NnController scaled;
  scaled.init(p);
  for (int k = 0; k < 200; ++k) {
    const Sample s = sampleAt(k);
    const ControllerOutput a = unit.step(s.ref, s.meas);
    const ControllerOutput b = scaled.step(s.ref, s.meas);
    for (int i = 0; i < kDof; ++i) {
      EXPECT_NEAR(b.tau_earth[i], p.inertia_scale[i] * a.tau_earth[i],
                  1e-9 * std::abs(b.tau_earth[i]) + 1e-12);
    }
    EXPECT_EQ(a.filtered_error, b.filtered_error);
  }
  // The weights evolved identically: S does not enter the tuning laws.
  EXPECT_EQ(unit.w(), scaled.w());
  EXPECT_EQ(unit.v(), scaled.v());
}

TEST(NnInertiaScaleTest, NonPositiveScaleIsRejected) {
  NnControllerParams p{};
  p.inertia_scale[2] = 0.0;
  EXPECT_FALSE(NnController::paramsValid(p));
  p.inertia_scale[2] = -1.0;
  EXPECT_FALSE(NnController::paramsValid(p));
  p.inertia_scale[2] = 1.0;
  EXPECT_TRUE(NnController::paramsValid(p));
}

}  // namespace
}  // namespace auv::core
