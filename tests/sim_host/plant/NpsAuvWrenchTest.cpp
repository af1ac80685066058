// NpsAuvWrenchTest.cpp — the forces-and-moments form (docs/nps-auv-model.md §7): equilibrium at rest,
// restoring, the documented hull resistance (steady surge speed under constant thrust), affinity in τ (the
// computed-torque identity), kinematics and consistency with the 17-state model.
#include "sim_host/plant/NpsAuvWrench.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "../../support/SameBits.hpp"
#include "core/Kinematics.hpp"
#include "sim_host/plant/NpsAuv.hpp"
#include "sim_host/plant/NpsAuvParameters.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace auv::sim {
namespace {

namespace np = npsauv;

::testing::AssertionResult allNear(const Vector6& a, const Vector6& b, double tol) {
  const double scale = std::max({a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), 1e-300});
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol * scale) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "max |a−b| = " << err << " > " << tol << "·" << scale
                                       << "\n a = " << a.transpose() << "\n b = " << b.transpose();
}

using auv::test::sameBits;

Vector6 vec(double a, double b, double c, double d, double e, double f) {
  Vector6 v;
  v << a, b, c, d, e, f;
  return v;
}

class NpsAuvWrenchVariants : public ::testing::TestWithParam<NpsVariant> {};

TEST_P(NpsAuvWrenchVariants, RestInEquilibriumGivesZeroAcceleration) {
  const NpsAuvWrench plant(NpsAuvConfig{GetParam(), true});
  const Vector6 eta = vec(10.0, -5.0, 30.0, 0.0, 0.0, 1.2);  // φ = θ = 0: zG restoring is zero
  const Vector6 nu_dot = plant.nuDot(eta, Vector6::Zero(), Vector6::Zero(), NpsCurrent{});
  EXPECT_EQ(nu_dot, Vector6::Zero());
  EXPECT_EQ(plant.etaDot(eta, Vector6::Zero()), Vector6::Zero());
}

TEST_P(NpsAuvWrenchVariants, RollAndPitchAtRestFeelOnlyTheZgRestoringMoment) {
  const NpsAuvWrench plant(NpsAuvConfig{GetParam(), true});
  const double phi = 0.2;
  const double theta = -0.15;
  const Vector6 eta = vec(0.0, 0.0, 5.0, phi, theta, 0.0);
  const double zgw = np::kZg_m * np::kWeight_N;  // 3257.4 N m
  const Vector6 tau_restoring =
      vec(0, 0, 0, -zgw * std::cos(theta) * std::sin(phi), -zgw * std::sin(theta), 0);
  const Vector6 nu_dot = plant.nuDot(eta, Vector6::Zero(), Vector6::Zero(), NpsCurrent{});
  EXPECT_TRUE(allNear(nu_dot, plant.massMatrixInverse() * tau_restoring, 1e-14));
  EXPECT_LT(nu_dot[3], 0.0);  // rolls back towards upright
  EXPECT_GT(nu_dot[4], 0.0);  // pitches back towards level
}

TEST_P(NpsAuvWrenchVariants, NuDotIsAffineInTauWithSlopeMinv) {
  const NpsAuvWrench plant(NpsAuvConfig{GetParam(), true});
  const Vector6 eta = vec(1.0, 2.0, 20.0, 0.1, -0.2, 0.7);
  const Vector6 nu = vec(1.3, 0.1, -0.05, 0.03, -0.04, 0.06);
  const NpsCurrent current{0.3, -0.5, 0.02};
  const Vector6 tau = vec(150.0, -40.0, 80.0, 12.0, -300.0, 55.0);
  const Vector6 a0 = plant.nuDot(eta, nu, Vector6::Zero(), current);
  const Vector6 a1 = plant.nuDot(eta, nu, tau, current);
  EXPECT_TRUE(allNear(a1 - a0, plant.massMatrixInverse() * tau, 1e-9));

  // Computed torque: τ = M(ν̇_des − nuDot(η, ν, 0, c)) reproduces ν̇_des.
  const Vector6 nu_dot_des = vec(0.05, -0.01, 0.02, 0.003, -0.004, 0.01);
  const Vector6 tau_ct = plant.massMatrix() * (nu_dot_des - a0);
  EXPECT_TRUE(allNear(plant.nuDot(eta, nu, tau_ct, current), nu_dot_des, 1e-10));
}

TEST_P(NpsAuvWrenchVariants, DerivativeIsEtaDotAndNuDotBitForBit) {
  // derivative() evaluates the attitude's sines and cosines once for J(η) and the restoring forces; the
  // simulator integrates it, so it must give exactly the bits of the two separate calls.
  const NpsAuvWrench plant(NpsAuvConfig{GetParam(), true});
  const Vector6 tau = vec(150.0, -40.0, 80.0, 12.0, -300.0, 55.0);
  const NpsCurrent current{0.3, -0.5, 0.02};
  for (const double theta : {-0.2, 0.0, std::numbers::pi / 2.0}) {
    const Vector6 eta = vec(1.0, 2.0, 20.0, 0.1, theta, 0.7);
    const Vector6 nu = vec(1.3, 0.1, -0.05, 0.03, -0.04, 0.06);
    State12 x;
    x << eta, nu;
    const State12 d = plant.derivative(x, tau, current);
    EXPECT_TRUE(sameBits(Vector6(d.head<6>()), plant.etaDot(eta, nu)));
    EXPECT_TRUE(sameBits(Vector6(d.tail<6>()), plant.nuDot(eta, nu, tau, current)));
  }
}

INSTANTIATE_TEST_SUITE_P(BothVariants, NpsAuvWrenchVariants,
                         ::testing::Values(NpsVariant::kMss, NpsVariant::kCorrected));

TEST(NpsAuvWrenchTest, SurgeResistanceIsSignedQuadratic) {
  const NpsAuvWrench plant;
  EXPECT_NEAR(plant.surgeResistanceCoefficient(), 55.42508125, 1e-9);  // r2·Cd0
  EXPECT_DOUBLE_EQ(plant.surgeResistance(2.0), -4.0 * plant.surgeResistanceCoefficient());
  EXPECT_DOUBLE_EQ(plant.surgeResistance(-2.0), 4.0 * plant.surgeResistanceCoefficient());  // opposes backing
}

TEST(NpsAuvWrenchTest, ConstantThrustConvergesToDocumentedSteadySpeed) {
  // τ_X = 100 N ⇒ u∞ = sqrt(100/55.425) = 1.3432 m/s. Surge time constant M11/sqrt(τ_X·c) ≈ 81 s,
  // so 900 s of RK4 at 20 Hz leave tanh's tail below 1e-9.
  const NpsAuvWrench plant;
  const Vector6 tau = vec(100.0, 0, 0, 0, 0, 0);
  const auto f = [&](double /*t*/, const State12& x) { return plant.derivative(x, tau, NpsCurrent{}); };
  State12 x = State12::Zero();
  const double h = 0.05;
  for (int k = 0; k < 18000; ++k) {
    x = rk4Step(f, k * h, x, h);
  }
  const double u_inf = std::sqrt(100.0 / 55.42508125);
  EXPECT_NEAR(u_inf, 1.3432, 1e-4);
  EXPECT_NEAR(x[6], u_inf, 1e-6);
  EXPECT_LT(x.tail<5>().cwiseAbs().maxCoeff(), 1e-6);  // v, w, p, q, r settle back to zero
  EXPECT_LT(std::abs(x[3]) + std::abs(x[4]), 1e-6);    // level attitude
  EXPECT_NEAR(x[0], 900.0 * u_inf, 150.0);             // travelled north, minus the acceleration phase
}

TEST(NpsAuvWrenchTest, EtaDotIsJacobianTimesNuAndFiniteAtPitchSingularity) {
  const NpsAuvWrench plant;
  const Vector6 eta = vec(0, 0, 0, 0.3, -0.4, 2.0);
  const Vector6 nu = vec(1.0, 0.2, -0.1, 0.05, 0.02, -0.03);
  EXPECT_EQ(plant.etaDot(eta, nu), Vector6(core::jacobian(eta) * nu));
  const Vector6 eta_vertical = vec(0, 0, 0, 0.1, std::numbers::pi / 2.0, 0.0);
  const Vector6 rates = plant.etaDot(eta_vertical, nu);
  EXPECT_TRUE(rates.allFinite());
}

TEST(NpsAuvWrenchTest, MatchesSeventeenStateModelWhenItsControlTermIsPureResistance) {
  // With fins at zero, n = 0 (ε = −1) and p = q = w = 0, npsauv.m's tau_control is −r2·Cd0·u_r² in X
  // only — the wrench form's X_res for u_r > 0 — so ν̇ must agree with τ = 0.
  for (const NpsVariant variant : {NpsVariant::kMss, NpsVariant::kCorrected}) {
    const NpsAuvConfig cfg{variant, true};
    const NpsAuv full(cfg);
    const NpsAuvWrench wrench(cfg);
    State17 x = State17::Zero();
    x << 1.2, 0.15, 0.0, 0.0, 0.0, 0.08, 5.0, 6.0, 7.0, 0.2, -0.1, 0.9, 0, 0, 0, 0, 0;
    const NpsCurrent current{0.2, 0.3, 0.0};
    const State17 xdot = full.derivative(x, Input5::Zero(), current);
    const Vector6 eta = x.segment<6>(6);
    const Vector6 nu = x.head<6>();
    EXPECT_TRUE(allNear(wrench.nuDot(eta, nu, Vector6::Zero(), current), xdot.head<6>(), 1e-12));
    EXPECT_TRUE(allNear(wrench.etaDot(eta, nu), xdot.segment<6>(6), 1e-15));
  }
}

TEST(NpsAuvWrenchTest, EvaluationDoesNotAllocate) {
  const NpsAuvWrench plant;
  State12 x = State12::Zero();
  x[6] = 1.0;
  x[3] = 0.1;
  const Vector6 tau = vec(100.0, 0, 0, 0, 0, 0);
  const auto f = [&](double /*t*/, const State12& s) { return plant.derivative(s, tau, NpsCurrent{}); };
  Eigen::internal::set_is_malloc_allowed(false);
  x = rk4Integrate(f, 0.0, x, 0.01, 10);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(x.allFinite());
}

}  // namespace
}  // namespace auv::sim
