// ThrusterModelTest.cpp — the simulated thruster/ESC must (1) settle on exactly the thrust the allocator
// asked for through its curve inversion, for every dynamics kind, (2) honour deadband and saturation of the
// shared curve, (3) fail safe to zero thrust after the command timeout and not before, and (4) reproduce von
// Benzon's third-order K(s): unit DC gain and the continuous step response at sample points.
#include "sim_host/thruster/ThrusterModel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/allocation/ThrustCurve.hpp"
#include "sim_host/plant/BlueRov2HeavyLayout.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace auv::sim {
namespace {

constexpr Scalar kDt = 1e-3;  //!< sim step [s]

core::ThrusterParams t200() {
  return blueRov2HeavyLayout().thrusters[0];
}

/// Asymmetric quadratic thruster with a deadband (T200-like numbers of docs/allocation.md §6).
core::ThrusterParams quadraticWithDeadband() {
  core::ThrusterParams p;
  p.curve = core::ThrustCurveKind::kQuadratic;
  p.max_forward_thrust_n = 51.5;
  p.max_reverse_thrust_n = 39.9;
  p.deadband_command = 0.07;
  return p;
}

ThrusterModelParams modelParams(const core::ThrusterParams& t, ThrusterDynamics d, Scalar timeout_s = 1.0) {
  ThrusterModelParams p;
  p.thruster = t;
  p.dynamics = d;
  p.time_constant_s = 0.02;
  p.command_timeout_s = timeout_s;
  return p;
}

/// Command c every step (fresh), for duration_s; returns the final thrust.
Scalar holdCommand(ThrusterModel& m, Scalar c, Scalar duration_s, Scalar t0_s = 0.0) {
  const int n = static_cast<int>(std::lround(duration_s / kDt));
  Scalar thrust = 0.0;
  for (int i = 0; i < n; ++i) {
    const Scalar now = t0_s + static_cast<Scalar>(i) * kDt;
    m.setCommand(c, now);
    thrust = m.step(now, kDt);
  }
  return thrust;
}

class ThrusterModelDynamics : public ::testing::TestWithParam<ThrusterDynamics> {};

TEST_P(ThrusterModelDynamics, SteadyThrustRoundTripsTheAllocatorsInversion) {
  const core::ThrusterParams curves[2] = {t200(), quadraticWithDeadband()};
  const Scalar targets_n[] = {-30.0, -12.5, -1.0, -0.05, 0.02, 0.7, 4.0, 17.3, 29.9};
  for (const core::ThrusterParams& curve : curves) {
    for (const Scalar target_n : targets_n) {
      ThrusterModel m;
      m.init(modelParams(curve, GetParam()));
      const Scalar c = core::thrustToCommand(curve, target_n);
      const Scalar thrust = holdCommand(m, c, 3.0);
      EXPECT_NEAR(thrust, target_n, 1e-9 * std::max(1.0, std::abs(target_n)))
          << "target " << target_n << " command " << c;
      EXPECT_EQ(thrust, m.thrust());
    }
  }
}

TEST_P(ThrusterModelDynamics, DeadbandGivesNoThrust) {
  const core::ThrusterParams curve = quadraticWithDeadband();
  for (const Scalar c : {0.0, 0.03, -0.05, 0.07, -0.07}) {
    ThrusterModel m;
    m.init(modelParams(curve, GetParam()));
    EXPECT_EQ(holdCommand(m, c, 1.0), 0.0) << "command " << c;
  }
  ThrusterModel m;
  m.init(modelParams(curve, GetParam()));
  EXPECT_GT(holdCommand(m, 0.08, 3.0), 0.0);  // just outside the deadband
}

TEST_P(ThrusterModelDynamics, SaturatesAtFullCommand) {
  const core::ThrusterParams curve = quadraticWithDeadband();
  for (const Scalar c : {1.0, 1.5, 100.0}) {
    ThrusterModel m;
    m.init(modelParams(curve, GetParam()));
    const Scalar thrust = holdCommand(m, c, 3.0);
    EXPECT_NEAR(thrust, 51.5, 1e-9) << "command " << c;
  }
  for (const Scalar c : {-1.0, -2.0}) {
    ThrusterModel m;
    m.init(modelParams(curve, GetParam()));
    EXPECT_NEAR(holdCommand(m, c, 3.0), -39.9, 1e-9) << "command " << c;  // asymmetric reverse
  }
  // The output never leaves the curve's range, also through full reversals.
  ThrusterModel m;
  m.init(modelParams(curve, GetParam()));
  for (int i = 0; i < 2000; ++i) {
    const Scalar now = static_cast<Scalar>(i) * kDt;
    m.setCommand(i < 1000 ? 1.0 : -1.0, now);
    const Scalar thrust = m.step(now, kDt);
    EXPECT_LE(thrust, 51.5);
    EXPECT_GE(thrust, -39.9);
  }
}

TEST_P(ThrusterModelDynamics, CommandTimeoutZeroesTheTargetAfterTimeoutAndNotBefore) {
  const Scalar timeout_s = 0.1;
  const core::ThrusterParams curve = t200();
  ThrusterModel m;
  m.init(modelParams(curve, GetParam(), timeout_s));
  EXPECT_EQ(m.targetThrust(0.0), 0.0);  // nothing received yet
  const Scalar c = core::thrustToCommand(curve, 10.0);
  m.setCommand(c, 0.0);  // the only command, at t = 0
  EXPECT_NEAR(m.targetThrust(0.0), 10.0, 1e-9);
  EXPECT_NEAR(m.targetThrust(0.05), 10.0, 1e-9);
  EXPECT_NEAR(m.targetThrust(timeout_s), 10.0, 1e-9);  // "longer than": not yet stale
  EXPECT_EQ(m.targetThrust(timeout_s + 1e-9), 0.0);
  EXPECT_EQ(m.targetThrust(5.0), 0.0);
  // A non-finite command is not fresh: it neither refreshes nor changes the command.
  m.setCommand(std::nan(""), 0.08);
  EXPECT_EQ(m.targetThrust(timeout_s + 1e-6), 0.0);
  EXPECT_EQ(m.lastCommand(), c);
  // A fresh command restarts the clock.
  m.setCommand(c, 2.0);
  EXPECT_NEAR(m.targetThrust(2.0 + 0.099), 10.0, 1e-9);
  EXPECT_EQ(m.targetThrust(2.0 + 0.101), 0.0);

  // Stepping: thrust decays to zero once the command is stale.
  ThrusterModel s;
  s.init(modelParams(curve, GetParam(), timeout_s));
  s.setSteadyState(10.0);
  s.setCommand(c, 0.0);
  Scalar at_timeout = 0.0;
  Scalar thrust = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const Scalar now = static_cast<Scalar>(i) * kDt;
    thrust = s.step(now, kDt);
    if (i == 99) {
      at_timeout = thrust;  // thrust at t = 0.1 s, before the command went stale
    }
  }
  EXPECT_NEAR(at_timeout, 10.0, 1e-9);
  EXPECT_NEAR(thrust, 0.0, 1e-9);
}

TEST_P(ThrusterModelDynamics, TimeoutCanBeDisabled) {
  ThrusterModel m;
  m.init(modelParams(t200(), GetParam(), 0.0));
  m.setCommand(0.5, 0.0);
  EXPECT_NEAR(m.targetThrust(1e6), core::commandToThrust(t200(), 0.5), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ThrusterModelDynamics,
                         ::testing::Values(ThrusterDynamics::kStatic, ThrusterDynamics::kFirstOrder,
                                           ThrusterDynamics::kThirdOrderVonBenzon));

TEST(ThrusterModel, FirstOrderLagMatchesExponential) {
  ThrusterModel m;
  m.init(modelParams(t200(), ThrusterDynamics::kFirstOrder));
  const Scalar target = core::commandToThrust(t200(), 0.6);
  for (int i = 1; i <= 500; ++i) {
    const Scalar now = static_cast<Scalar>(i - 1) * kDt;
    m.setCommand(0.6, now);
    const Scalar thrust = m.step(now, kDt);
    const Scalar t = static_cast<Scalar>(i) * kDt;
    ASSERT_NEAR(thrust, target * (1.0 - std::exp(-t / 0.02)), 1e-12) << "t = " << t;
  }
}

// Reference K(s) = (6136 s + 108700)/(s³ + 89 s² + 9258 s + 108700) (docs/bluerov2-heavy.md §2.6), realised
// here independently of the model, in observable canonical form: ẋ₁ = −a₂x₁ + x₂, ẋ₂ = −a₁x₁ + x₃ + b₁u,
// ẋ₃ = −a₀x₁ + b₀u, y = x₁.
using Vector3s = Eigen::Matrix<Scalar, 3, 1>;
Vector3s observableForm(const Vector3s& x, Scalar u) {
  Vector3s dx;
  dx << -89.0 * x(0) + x(1), -9258.0 * x(0) + x(2) + 6136.0 * u, -108700.0 * x(0) + 108700.0 * u;
  return dx;
}

TEST(ThrusterModel, ThirdOrderHasUnitDcGainAndMatchesTheContinuousStepResponse) {
  const Scalar step_n = 10.0;
  const Scalar c = core::thrustToCommand(t200(), step_n);
  ASSERT_NEAR(core::commandToThrust(t200(), c), step_n, 1e-12);

  // Fine-step RK4 of the continuous system (h = 10 µs), sampled every 1 ms up to 1.5 s.
  const int samples = 1500;
  std::vector<Scalar> reference(static_cast<std::size_t>(samples) + 1, 0.0);
  {
    const auto f = [&](Scalar /*t*/, const Vector3s& x) -> Vector3s { return observableForm(x, step_n); };
    Vector3s x = Vector3s::Zero();
    for (int k = 1; k <= samples; ++k) {
      x = rk4Integrate(f, static_cast<Scalar>(k - 1) * 1e-3, x, 1e-3, 100);
      reference[static_cast<std::size_t>(k)] = x(0);
    }
  }
  Scalar peak = 0.0;
  Scalar peak_t = 0.0;
  for (int k = 0; k <= samples; ++k) {
    if (reference[static_cast<std::size_t>(k)] > peak) {
      peak = reference[static_cast<std::size_t>(k)];
      peak_t = static_cast<Scalar>(k) * 1e-3;
    }
  }
  // The model at two sim steps (exact ZOH discretisation: step-size independent at the sample points).
  for (const int stride : {1, 10}) {
    ThrusterModel m;
    m.init(modelParams(t200(), ThrusterDynamics::kThirdOrderVonBenzon, 10.0));
    const Scalar dt = static_cast<Scalar>(stride) * 1e-3;
    Scalar worst = 0.0;
    for (int k = stride; k <= samples; k += stride) {
      const Scalar now = static_cast<Scalar>(k - stride) * 1e-3;
      m.setCommand(c, now);
      const Scalar thrust = m.step(now, dt);
      worst = std::max(worst, std::abs(thrust - reference[static_cast<std::size_t>(k)]));
    }
    std::printf("K(s) step %.1f N, dt = %d ms: max |model - continuous| = %.3e N\n", step_n, stride, worst);
    EXPECT_LT(worst, 1e-9 * step_n) << "dt = " << dt;
  }
  // Shape, for the record: 63 % after ≈ 20 ms, ≈ 99.9 % at 40 ms (complex pair −37.9 ± 82.6j, ζ = 0.417),
  // a dip to ≈ 85 % at 75 ms, then the slow real pole −13.16 rad/s (nearly cancelled by the zero at
  // −17.7 rad/s) creeps back to 100 %.
  Scalar t63 = 0.0;
  Scalar dip = step_n;
  for (int k = 1; k <= samples; ++k) {
    const Scalar y = reference[static_cast<std::size_t>(k)];
    if (t63 == 0.0 && y >= (1.0 - std::exp(-1.0)) * step_n) {
      t63 = static_cast<Scalar>(k) * 1e-3;
    }
    if (k > 40 && k < 200) {
      dip = std::min(dip, y);
    }
  }
  std::printf("K(s) step response: peak %.6f N at %.3f s, 63 %% at %.3f s, dip %.4f N, y(1.5 s) %.12f N\n",
              peak, peak_t, t63, dip, reference.back());
  EXPECT_NEAR(reference.back(), step_n, 1e-6 * step_n);  // unit DC gain, settled
  EXPECT_LE(peak, step_n * (1.0 + 1e-12));               // never above the target for a step
}

TEST(ThrusterModel, ThirdOrderOutputStaysInTheCurveRangeOnReversal) {
  ThrusterModel m;
  m.init(modelParams(t200(), ThrusterDynamics::kThirdOrderVonBenzon, 10.0));
  m.setSteadyState(30.4);
  Scalar lowest = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Scalar now = static_cast<Scalar>(i) * kDt;
    m.setCommand(-1.0, now);
    lowest = std::min(lowest, m.step(now, kDt));
  }
  std::printf("K(s) full reversal +30.4 -> -30.4 N: lowest thrust %.6f N\n", lowest);
  EXPECT_GE(lowest, -30.4);
  EXPECT_NEAR(m.thrust(), -30.4, 1e-8);
}

TEST(ThrusterModel, SteadyStateInitialisation) {
  for (const ThrusterDynamics d : {ThrusterDynamics::kFirstOrder, ThrusterDynamics::kThirdOrderVonBenzon}) {
    ThrusterModel m;
    m.init(modelParams(t200(), d));
    m.setSteadyState(-7.5);
    EXPECT_EQ(m.thrust(), -7.5);
    const Scalar c = core::thrustToCommand(t200(), -7.5);
    const Scalar after = holdCommand(m, c, 0.2);
    EXPECT_NEAR(after, -7.5, 1e-9);  // no transient when already at steady state
  }
}

}  // namespace
}  // namespace auv::sim
