// ComputedTorqueLawTest.cpp — the computed-torque law in the core: its closed form at the origin (J = I),
// the model's unforced acceleration cancelled, guards; and through ControlCore the same pipeline as the NN
// and PD laws (reference → law → allocation → safe state, rate memory cleared on a fault), refused without
// a model.
#include "core/ct/ComputedTorqueLaw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "TestLayouts.hpp"
#include "core/ControlCore.hpp"
#include "core/Kinematics.hpp"

namespace auv::core {
namespace {

/// M = diag(m) [kg, kg m²] and a linear damping: ν̇(τ = 0) = −M⁻¹ D ν.
class LinearModel final : public CtModel {
 public:
  LinearModel() {
    m_.setZero();
    m_.diagonal() << 100.0, 110.0, 120.0, 10.0, 12.0, 14.0;
    d_ = Vector6::Constant(20.0);  // [N s/m, N m s/rad]
  }
  [[nodiscard]] const Matrix6& massMatrix() const override { return m_; }
  [[nodiscard]] Vector6 unforcedAcceleration(const Vector6& /*eta*/, const Vector6& nu) const override {
    return -(d_.cwiseProduct(nu)).cwiseQuotient(m_.diagonal());
  }

 private:
  Matrix6 m_;
  Vector6 d_;
};

TEST(ComputedTorqueLaw, ClosedFormAtTheOrigin) {
  const LinearModel model;
  ComputedTorqueLaw law;
  const Vector6 lambda = Vector6::Constant(2.0);  // [1/s]
  law.init(lambda, &model);
  ReferenceSample ref;
  ref.eta_d << 1.0, -0.5, 0.2, 0.0, 0.0, 0.1;  // [m, rad]
  ref.eta_d_ddot << 0.1, 0.0, 0.0, 0.0, 0.0, 0.05;
  Measurement meas;  // at the origin, at rest: J = I, J̇ν = 0, no damping
  const ControllerOutput out = law.step(ref, meas);
  ASSERT_EQ(out.faults, kFaultNone);
  // τ = M (η̈d + Λ² e)
  const Vector6 expected =
      model.massMatrix() * (ref.eta_d_ddot + lambda.cwiseProduct(lambda).cwiseProduct(ref.eta_d));
  EXPECT_LT((out.tau_body - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((out.tau_earth - expected).cwiseAbs().maxCoeff(), 1e-9);  // J = I: both frames agree
  EXPECT_EQ(out.error, trackingError(ref.eta_d, meas.eta));
  EXPECT_EQ(out.w_norm, 0.0);
  // Moving: the damping the model predicts is cancelled, and ė = −ν adds 2Λ(−ν).
  meas.nu << 0.5, 0.0, 0.0, 0.0, 0.0, 0.0;  // surge [m/s]
  const ControllerOutput moving = law.step(ref, meas);
  EXPECT_NEAR(moving.tau_body[kX], 100.0 * (0.1 + 4.0 * 1.0 - 2.0 * 2.0 * 0.5) + 20.0 * 0.5, 1e-6);
}

TEST(ComputedTorqueLaw, GuardsNeverReturnNaN) {
  const LinearModel model;
  ComputedTorqueLaw law;
  law.init(Vector6::Constant(2.0), &model);
  Measurement meas;
  meas.nu[kYaw] = std::numeric_limits<Scalar>::quiet_NaN();
  const ControllerOutput bad = law.step(ReferenceSample{}, meas);
  EXPECT_EQ(bad.faults, kFaultNonFiniteInput);
  EXPECT_EQ(bad.tau_body, Vector6::Zero());
  ComputedTorqueLaw no_model;
  no_model.init(Vector6::Constant(2.0), nullptr);
  EXPECT_FALSE(no_model.hasModel());
  EXPECT_NE(no_model.step(ReferenceSample{}, Measurement{}).faults & kFaultNonFiniteOutput, 0U);
}

CoreParams ctParams() {
  CoreParams p{};
  p.controller.mode = ControllerMode::kComputedTorque;
  p.controller.lambda = Vector6::Constant(2.0);
  p.reference.mode = ReferenceMode::kHold;
  p.reference.hold_eta << 0.5, -0.2, 0.3, 0.0, 0.0, 0.2;
  p.thrusters = test::eightThrusterLayout(40.0, 32.0, 100.0);  // rate limit: the rate memory matters
  return p;
}

TEST(ComputedTorqueLaw, ControlCoreRunsItThroughTheOnePipeline) {
  const LinearModel model;
  ControlCore core;
  EXPECT_FALSE(core.init(ctParams(), Vector6::Zero()));  // computed torque needs a model
  ASSERT_TRUE(core.init(ctParams(), Vector6::Zero(), &model));
  // The same reference and allocator, stepped by hand.
  const CoreParams p = ctParams();
  ReferenceGenerator reference;
  reference.init(p.reference, Vector6::Zero());
  ControlAllocator allocator;
  ASSERT_TRUE(allocator.init(p.thrusters, p.allocation));
  ComputedTorqueLaw law;
  law.init(p.controller.lambda, &model);
  Measurement m;
  for (std::uint64_t k = 0; k < 100U; ++k) {
    const CoreOutput& out = core.step(m, k);
    const ReferenceSample ref = reference.step();
    const ControllerOutput c = law.step(ref, m);
    const AllocationResult a = allocator.allocate(c.tau_body);
    ASSERT_EQ(out.control.tau_body, c.tau_body) << k;
    ASSERT_EQ(out.allocation.command, a.command) << k;
    ASSERT_EQ(out.faults, c.faults | a.faults) << k;
    ASSERT_FALSE(out.safe_state);
    ASSERT_FALSE(out.adaptation_held);
    m.nu[kX] = 0.01 * static_cast<Scalar>(k);  // some motion [m/s]
  }
  EXPECT_GT(core.last().allocation.command.cwiseAbs().maxCoeff(), 0.0);
  // A non-finite measurement: exact zero at once, like the NN and PD laws, and the rate limit restarts from
  // rest (the next finite tick's thrust is within one rate step of zero).
  m.nu[kZ] = std::nan("");
  const CoreOutput& stop = core.step(m, 100U);
  EXPECT_TRUE(stop.safe_state);
  EXPECT_EQ(stop.allocation.command, ThrusterVector::Zero());
  EXPECT_NE(stop.faults & kFaultNonFiniteInput, 0U);
  m.nu[kZ] = 0.0;
  const CoreOutput& again = core.step(m, 101U);
  EXPECT_FALSE(again.safe_state);
  EXPECT_LE(again.allocation.thrust_n.cwiseAbs().maxCoeff(), 100.0 * p.allocation.dt_s + 1e-12);
}

}  // namespace
}  // namespace auv::core
