// NnNormIdentityTest.cpp — the step keeps ‖Ŵ‖² and ‖V̂‖² from the update identities instead of summing
// the weights (firmware/core/nn/NnController.hpp, "Arithmetic"). Over a long learning run the cached norms
// must stay at the norms of the weights themselves, to round-off; and the guard built on them must still
// leave huge gains with r = 0 clean.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "core/Kinematics.hpp"
#include "core/nn/NnController.hpp"

namespace auv::core {
namespace {

TEST(NnNormIdentityTest, CachedNormsStayTheWeightsOwnOver60000LearningSteps) {
  NnControllerParams p;  // paper gains
  p.init_w_range = 0.5;  // both layers non-zero from the start: every term of both identities is live
  p.kappa = 0.02;        // the shipped leakage: the factors k differ from 1
  NnController c;
  c.init(p);
  Vector6 eta = Vector6::Zero();
  Vector6 eta_dot = Vector6::Zero();
  const Vector6 mass = (Vector6() << 50.0, 50.0, 50.0, 10.0, 10.0, 10.0).finished();  // [kg, kg m²]
  const Vector6 bias = (Vector6() << 120.0, -80.0, 60.0, 4.0, -3.0, 5.0).finished();  // [N, N m]
  constexpr Scalar kDt = 0.001;                                                       // [s]
  double worst_w = 0.0;
  double worst_v = 0.0;
  for (int n = 0; n < 60'000; ++n) {
    const Scalar t = kDt * n;
    ReferenceSample ref;
    for (int k = 0; k < kDof; ++k) {
      ref.eta_d[k] = 0.5 * std::sin(0.4 * t + k);
      ref.eta_d_dot[k] = 0.2 * std::cos(0.4 * t + k);
      ref.eta_d_ddot[k] = -0.08 * std::sin(0.4 * t + k);
    }
    Measurement meas;
    meas.eta = eta;
    meas.nu = eta_dot;  // small angles: ν ≈ η̇ is good enough for a plant that only has to move the error
    const ControllerOutput out = c.step(ref, meas);
    ASSERT_EQ(out.faults, kFaultNone) << "step " << n;
    eta_dot += kDt * (out.tau_earth - bias).cwiseQuotient(mass);
    eta += kDt * eta_dot;
    if (n % 1000 == 999) {
      worst_w = std::max(worst_w, std::abs(out.w_norm - c.w().norm()) / c.w().norm());
      worst_v = std::max(worst_v, std::abs(out.v_norm - c.v().norm()) / c.v().norm());
    }
  }
  std::printf("worst relative error of the cached norms: Ŵ %.3e, V̂ %.3e\n", worst_w, worst_v);
  EXPECT_LT(worst_w, 1e-11);
  EXPECT_LT(worst_v, 1e-11);
}

TEST(NnNormIdentityTest, HugeGainsWithZeroErrorUpdateToFiniteWeights) {
  NnControllerParams p;
  p.f_gain = 1e300;  // a = dt·f·(σ̄ − σ̂′z) ≈ 1e297: ‖a‖² alone overflows, a·rᵀ with r = 0 does not
  p.g_gain = 1e300;
  p.init_w_range = 1.0;
  NnController c;
  c.init(p);
  const ControllerOutput out = c.step(ReferenceSample{}, Measurement{});  // on the trajectory: r = 0
  EXPECT_EQ(out.faults, kFaultNone);
  EXPECT_TRUE(c.w().allFinite());
  EXPECT_TRUE(c.v().allFinite());
  EXPECT_NEAR(out.w_norm, c.w().norm(), 1e-12 * c.w().norm());
}

// The guard before the in-place update covers V̂ on its own: a hidden-layer rate so large that only the V̂
// update overflows (‖x̄bᵀ‖ > 1e154 while Ŵ's update stays finite) is refused whole, both layers kept.
TEST(NnNormIdentityTest, AnUpdateThatOverflowsOnlyVIsRefusedAndBothLayersKept) {
  NnControllerParams p;
  p.g_gain = 1e300;      // b = dt·g·σ′⊙(Ŵr) ≈ 1e296: x̄bᵀ is finite, its squared norm is not
  p.init_w_range = 1.0;  // Ŵr ≠ 0, so b ≠ 0
  NnController c;
  c.init(p);
  const NnWMatrix w_before = c.w();
  const NnVMatrix v_before = c.v();
  ReferenceSample ref;
  ref.eta_d[kX] = 0.5;  // [m] r ≠ 0
  const ControllerOutput out = c.step(ref, Measurement{});
  EXPECT_EQ(out.faults, static_cast<std::uint32_t>(kFaultNonFiniteOutput));
  EXPECT_TRUE(c.w() == w_before);
  EXPECT_TRUE(c.v() == v_before);
}

}  // namespace
}  // namespace auv::core
