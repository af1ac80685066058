// BlueRov2HeavyThrusterLoopTest.cpp — the whole simulated actuation chain agrees on signs and magnitudes:
// a body wrench → minimum-norm thrusts through B of the default layout → bus commands through the shared
// curve inversion → ThrusterBank (von Benzon K(s)) → τ = B·T → BlueRov2Heavy. Holding a surge wrench plus
// the net-weight trim must give the analytic terminal speed at constant depth and level attitude.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "sim_host/plant/BlueRov2Heavy.hpp"
#include "sim_host/plant/BlueRov2HeavyLayout.hpp"
#include "sim_host/plant/Rk4.hpp"
#include "sim_host/thruster/ThrusterBank.hpp"

namespace auv::sim {
namespace {

using State12 = Eigen::Matrix<Scalar, 12, 1>;

TEST(BlueRov2HeavyThrusterLoop, SurgeWrenchThroughThrustersReachesTerminalSpeedLevel) {
  const BlueRov2Heavy rov;
  const core::ThrusterLayout layout = blueRov2HeavyLayout();
  const core::EffectivenessMatrix b = core::buildEffectiveness(layout);
  const Scalar surge_n = 20.0;
  Vector6 tau = rov.restoring(Vector6::Zero());  // trim: cancel the ≈ 0.98 N net weight
  tau[0] = surge_n;
  // Minimum-norm thrusts T = Bᵀ (B Bᵀ)⁻¹ τ (B has full row rank).
  const Matrix6 bbt = b * b.transpose();
  const Vector6 lambda = bbt.ldlt().solve(tau);
  const core::ThrusterVector thrust = b.transpose() * lambda;
  ASSERT_LT((b * thrust - tau).norm(), 1e-12);
  core::ThrusterVector commands = core::ThrusterVector::Zero();
  for (int i = 0; i < layout.count; ++i) {
    commands[i] = core::thrustToCommand(layout.thrusters[static_cast<std::size_t>(i)], thrust[i]);
  }

  ThrusterBank bank;
  bank.init(layout, ThrusterDynamics::kThirdOrderVonBenzon, 0.02, 0.1);
  const Scalar dt = 1e-3;
  State12 x = State12::Zero();
  for (int k = 0; k < 30000; ++k) {  // 30 s
    const Scalar now = static_cast<Scalar>(k) * dt;
    bank.setCommands(commands, now);
    bank.step(now, dt);
    const Vector6 wrench = bank.wrench(b);  // held over the step (ZOH)
    const auto f = [&](Scalar /*t*/, const State12& s) -> State12 {
      State12 ds;
      ds.head<6>() = rov.etaDot(s.head<6>(), s.tail<6>());
      ds.tail<6>() = rov.nuDot(s.head<6>(), s.tail<6>(), wrench, Vector3::Zero());
      return ds;
    };
    x = rk4Step(f, now, x, dt);
  }
  // −(X_u + X_|u|u u) u = X ⇒ 141 u² + 13.7 u − 20 = 0 (docs/bluerov2-heavy.md §2.3).
  const Scalar u_terminal = (-13.7 + std::sqrt(13.7 * 13.7 + 4.0 * 141.0 * surge_n)) / (2.0 * 141.0);
  std::printf(
      "surge %.1f N through 8 T200: u = %.6f m/s (analytic %.6f), x = %.3f m, depth drift %.2e m, "
      "pitch %.2e rad\n",
      surge_n, x[6], u_terminal, x[0], x[2], x[4]);
  EXPECT_NEAR(x[6], u_terminal, 1e-6);
  EXPECT_GT(x[0], 25.0 * u_terminal);  // it went forward (North, heading 0)
  // Depth held: the thrusters' transient is common to all, so only a tiny transient depth change.
  EXPECT_LT(std::abs(x[2]), 1e-3);
  EXPECT_LT(x.segment<3>(3).norm(), 1e-6);  // level, no yaw
  EXPECT_LT(std::abs(x[1]), 1e-6);          // no sideways motion
}

}  // namespace
}  // namespace auv::sim
