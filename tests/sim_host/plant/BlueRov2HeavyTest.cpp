// BlueRov2HeavyTest.cpp — checks the BlueROV2 Heavy plant against physics it must obey: M symmetric positive
// definite with the docs/bluerov2-heavy.md §2 values, C(ν) skew-symmetric (no work done by Coriolis forces,
// so kinetic energy is conserved without damping/restoring), damping dissipative, restoring = Fossen's
// hydrostatic wrench, J(η) consistent with closed-form rigid motion, the current formulation equivalent to
// the absolute-velocity one, and the ≈ 1 N heavy vehicle sinking at the rate (W − B) through M and D predict.
#include "sim_host/plant/BlueRov2Heavy.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "../../support/SameBits.hpp"
#include "core/Kinematics.hpp"
#include "sim_host/env/GaussianRng.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace auv::sim {
namespace {

using State12 = Eigen::Matrix<Scalar, 12, 1>;

using auv::test::sameBits;

Matrix3 skew(const Vector3& a) {
  Matrix3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

Vector6 randomVector(GaussianRng& rng, Scalar scale) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) {
    v[i] = scale * rng.gaussian();
  }
  return v;
}

TEST(BlueRov2Heavy, MassMatrixIsSymmetricPositiveDefiniteWithTableValues) {
  const BlueRov2Heavy rov;
  const Matrix6& m = rov.massMatrix();
  EXPECT_TRUE(m.isApprox(m.transpose(), 0.0));
  const Eigen::LLT<Matrix6> llt(m);
  EXPECT_EQ(llt.info(), Eigen::Success);
  // docs/bluerov2-heavy.md §2.2: M = diag(19.86, 20.62, 32.18, 0.449, 0.365, 0.592).
  Vector6 expected;
  expected << 19.86, 20.62, 32.18, 0.449, 0.365, 0.592;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(m(i, i), expected[i], 1e-12) << "DOF " << i;
  }
  EXPECT_NEAR((m - Matrix6(m.diagonal().asDiagonal())).norm(), 0.0, 0.0);
  EXPECT_TRUE((rov.massMatrixInverse() * m).isApprox(Matrix6::Identity(), 1e-15));
}

TEST(BlueRov2Heavy, CoriolisIsSkewSymmetricAndDoesNoWork) {
  const BlueRov2Heavy rov;
  GaussianRng rng(42);
  for (int k = 0; k < 200; ++k) {
    const Vector6 nu = randomVector(rng, 1.0);
    const Matrix6 c_rb = rov.rigidBodyCoriolis(nu);
    const Matrix6 c_a = rov.addedMassCoriolis(nu);
    const Matrix6 c = rov.coriolis(nu);
    EXPECT_LT((c_rb + c_rb.transpose()).norm(), 1e-14);
    EXPECT_LT((c_a + c_a.transpose()).norm(), 1e-14);
    EXPECT_TRUE(c.isApprox(c_rb + c_a, 1e-15));
    const Scalar power = nu.dot(c * nu);
    EXPECT_LT(std::abs(power), 1e-12 * (1.0 + (c * nu).norm() * nu.norm())) << "sample " << k;
  }
}

TEST(BlueRov2Heavy, CoriolisHasFossenSigns) {
  const BlueRov2Heavy rov;
  // Turning while surging: centripetal Y = (m − X_u̇) u r = 19.86 u r (rigid body + added mass).
  Vector6 nu = Vector6::Zero();
  nu[0] = 0.5;
  nu[5] = 0.3;
  const Vector6 f1 = rov.coriolis(nu) * nu;
  EXPECT_NEAR(f1[1], 19.86 * 0.5 * 0.3, 1e-12);
  EXPECT_NEAR(f1[0], 0.0, 1e-15);
  // Munk moment in sideslip: C_A gives N = (A₂₂,lin − A₁₁,lin) u v = (−Y_v̇ + X_u̇) u v = 0.76 u v.
  nu.setZero();
  nu[0] = 0.4;
  nu[1] = 0.2;
  const Vector6 f2 = rov.coriolis(nu) * nu;
  EXPECT_NEAR(f2[5], (7.12 - 6.36) * 0.4 * 0.2, 1e-12);
  EXPECT_NEAR(f2.head<5>().norm(), 0.0, 1e-15);
}

TEST(BlueRov2Heavy, KineticEnergyIsConservedWithoutDampingAndRestoring) {
  const BlueRov2Heavy rov;
  const Matrix6& m = rov.massMatrix();
  const Matrix6& m_inv = rov.massMatrixInverse();
  // Only the inertial terms: M ν̇ = −C(ν) ν.
  const auto f = [&](Scalar /*t*/, const Vector6& nu) -> Vector6 {
    const Vector6 rhs = -(rov.coriolis(nu) * nu);
    return m_inv * rhs;
  };
  Vector6 nu0;
  nu0 << 0.5, -0.3, 0.2, 0.8, -0.6, 1.0;
  const Scalar e0 = 0.5 * nu0.dot(m * nu0);
  const Scalar duration_s = 20.0;
  Scalar drift[2] = {0.0, 0.0};
  const Scalar steps[2] = {1e-3, 1e-2};
  for (int k = 0; k < 2; ++k) {
    const int n = static_cast<int>(std::lround(duration_s / steps[k]));
    Vector6 nu = nu0;
    Scalar worst = 0.0;
    for (int i = 0; i < n; ++i) {
      nu = rk4Step(f, static_cast<Scalar>(i) * steps[k], nu, steps[k]);
      const Scalar e = 0.5 * nu.dot(m * nu);
      worst = std::max(worst, std::abs(e - e0) / e0);
    }
    drift[k] = worst;
    // The motion is not trivial: the angular velocity changed direction.
    EXPECT_GT((nu - nu0).norm(), 0.1);
  }
  std::printf("kinetic energy E0 = %.6f J, max relative drift over %.0f s: h=1 ms %.3e, h=10 ms %.3e\n", e0,
              duration_s, drift[0], drift[1]);
  EXPECT_LT(drift[0], 1e-11);
  EXPECT_LT(drift[1], 1e-7);
}

TEST(BlueRov2Heavy, DampingIsDissipativeWithTableValues) {
  const BlueRov2Heavy rov;
  Vector6 nu;
  nu << 0.5, -0.2, 0.1, -0.3, 0.4, -0.6;
  const Matrix6 d = rov.damping(nu);
  Vector6 expected;
  // −(X_u + X_|u|u |u|) … with docs/bluerov2-heavy.md §2.3 values.
  expected << 13.7 + 141.0 * 0.5, 217.0 * 0.2, 33.0 + 190.0 * 0.1, 1.19 * 0.3, 0.8 + 0.47 * 0.4, 1.5 * 0.6;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(d(i, i), expected[i], 1e-12) << "DOF " << i;
  }
  GaussianRng rng(7);
  for (int k = 0; k < 100; ++k) {
    const Vector6 v = randomVector(rng, 1.0);
    EXPECT_GE(v.dot(rov.damping(v) * v), 0.0);
  }
}

TEST(BlueRov2Heavy, RestoringEqualsHydrostaticWrenchFromRotations) {
  const BlueRov2Heavy rov;
  const Scalar w = rov.params().weight_n;
  const Scalar b = rov.params().buoyancy_n;
  EXPECT_NEAR(w, 132.57, 1e-9);
  EXPECT_NEAR(b, 131.588, 1e-9);
  GaussianRng rng(3);
  for (int k = 0; k < 100; ++k) {
    Vector6 eta = randomVector(rng, 0.7);
    // Independent form: g(η) = −[f_g + f_b; r_g × f_g + r_b × f_b], f_g = Rᵀ[0 0 W], f_b = −Rᵀ[0 0 B].
    const Matrix3 r = core::rotationZyx(eta[3], eta[4], eta[5]);
    const Vector3 f_g = r.transpose() * Vector3(0.0, 0.0, w);
    const Vector3 f_b = -(r.transpose() * Vector3(0.0, 0.0, b));
    const Vector3 r_b = rov.params().cb_m;
    Vector6 expected;
    expected.head<3>() = -(f_g + f_b);
    expected.tail<3>() = -(r_b.cross(f_b));
    EXPECT_LT((rov.restoring(eta) - expected).norm(), 1e-13) << "sample " << k;
  }
  // Level: only the net weight (W − B ≈ 0.982 N) pushes down, g = [0 0 −(W−B) 0 0 0].
  const Vector6 g0 = rov.restoring(Vector6::Zero());
  EXPECT_NEAR(g0[2], -(w - b), 1e-12);
  EXPECT_NEAR(g0.norm(), w - b, 1e-12);
  // CB above CG: a positive roll/pitch gives a positive g (restoring moment −g opposes it).
  Vector6 eta = Vector6::Zero();
  eta[3] = 0.2;
  EXPECT_NEAR(rov.restoring(eta)[3], 0.01 * b * std::sin(0.2), 1e-12);
  eta[3] = 0.0;
  eta[4] = -0.1;
  EXPECT_NEAR(rov.restoring(eta)[4], 0.01 * b * std::sin(-0.1), 1e-12);
}

TEST(BlueRov2Heavy, NuDotIsAffineInTauWithSlopeInverseMass) {
  const BlueRov2Heavy rov;
  GaussianRng rng(11);
  for (int k = 0; k < 50; ++k) {
    const Vector6 eta = randomVector(rng, 0.5);
    const Vector6 nu = randomVector(rng, 0.5);
    const Vector6 tau = randomVector(rng, 20.0);
    const Vector3 current = randomVector(rng, 0.3).head<3>();
    const Vector6 base = rov.nuDot(eta, nu, Vector6::Zero(), current);
    const Vector6 forced = rov.nuDot(eta, nu, tau, current);
    const Vector6 slope = rov.massMatrixInverse() * tau;
    EXPECT_LT((forced - base - slope).norm(), 1e-12 * (1.0 + slope.norm()));
  }
}

TEST(BlueRov2Heavy, DerivativeIsEtaDotAndNuDotBitForBit) {
  // derivative() evaluates the attitude's sines and cosines once for J(η), the body current and the
  // restoring forces; the simulator integrates it, so it must give exactly the bits of the two calls.
  const BlueRov2Heavy rov;
  GaussianRng rng(7U);
  const Vector3 current(0.2, -0.1, 0.05);
  for (int trial = 0; trial < 8; ++trial) {
    const Vector6 eta = randomVector(rng, 0.5);
    const Vector6 nu = randomVector(rng, 0.3);
    const Vector6 tau = randomVector(rng, 20.0);
    State12 x;
    x << eta, nu;
    const State12 d = rov.derivative(x, tau, current);
    EXPECT_TRUE(sameBits(Vector6(d.head<6>()), rov.etaDot(eta, nu)));
    EXPECT_TRUE(sameBits(Vector6(d.tail<6>()), rov.nuDot(eta, nu, tau, current)));
  }
}

TEST(BlueRov2Heavy, RelativeVelocityFormEqualsAbsoluteForm) {
  // Fossen 2021 §10.3: M_RB ν̇ + C_RB(ν)ν + M_A ν̇_r + C_A(ν_r)ν_r + D(ν_r)ν_r + g(η) = τ with
  // ν̇_r = ν̇ − ν̇_c, ν̇_c = [−ω × v_c^b; 0]. Solve this absolute form for ν̇ and compare with nuDot.
  const BlueRov2Heavy rov;
  const BlueRov2HeavyParams& p = rov.params();
  Matrix6 m_rb = Matrix6::Zero();
  m_rb.diagonal() << p.mass_kg, p.mass_kg, p.mass_kg, p.inertia_kg_m2;
  const Matrix6 m_a = rov.massMatrix() - m_rb;
  GaussianRng rng(5);
  for (int k = 0; k < 50; ++k) {
    const Vector6 eta = randomVector(rng, 0.6);
    const Vector6 nu = randomVector(rng, 0.6);
    const Vector6 tau = randomVector(rng, 15.0);
    const Vector3 current = randomVector(rng, 0.4).head<3>();
    const Vector6 nu_c = rov.bodyCurrent(eta, current);
    const Vector6 nu_r = nu - nu_c;
    Vector6 nu_c_dot = Vector6::Zero();
    nu_c_dot.head<3>() = -nu.tail<3>().cross(nu_c.head<3>());
    const Vector6 rhs = tau - rov.rigidBodyCoriolis(nu) * nu - rov.addedMassCoriolis(nu_r) * nu_r -
                        rov.damping(nu_r) * nu_r - rov.restoring(eta) + m_a * nu_c_dot;
    const Vector6 expected = rov.massMatrixInverse() * rhs;
    const Vector6 got = rov.nuDot(eta, nu, tau, current);
    EXPECT_LT((got - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "sample " << k;
  }
}

TEST(BlueRov2Heavy, VehicleDriftingWithCurrentFeelsNoHydrodynamicForce) {
  const BlueRov2Heavy rov;
  Vector6 eta = Vector6::Zero();
  eta[5] = 0.5 * 3.141592653589793;      // heading East
  const Vector3 current(0.3, 0.0, 0.0);  // flowing North
  const Vector6 nu_c = rov.bodyCurrent(eta, current);
  EXPECT_NEAR(nu_c[0], 0.0, 1e-15);
  EXPECT_NEAR(nu_c[1], -0.3, 1e-15);       // North is to port when heading East
  const Vector6 tau = rov.restoring(eta);  // trim the net weight
  EXPECT_LT(rov.nuDot(eta, nu_c, tau, current).norm(), 1e-15);
  // Holding station (ν = 0) in the current: drag pushes the vehicle downstream.
  const Vector6 still = rov.nuDot(eta, Vector6::Zero(), tau, current);
  EXPECT_LT(still[1], 0.0);  // dragged towards North = port (−y)
  EXPECT_NEAR(still[1], -(217.0 * 0.3 * 0.3) / 20.62, 1e-12);
}

Matrix3 expSkew(const Vector3& omega, Scalar t) {
  const Scalar w = omega.norm();
  const Matrix3 s = skew(omega);
  return Matrix3::Identity() + std::sin(w * t) / w * s + (1.0 - std::cos(w * t)) / (w * w) * s * s;
}

TEST(BlueRov2Heavy, EtaDotIntegratesToClosedFormRigidMotion) {
  const BlueRov2Heavy rov;
  Vector6 nu;
  nu << 0.3, -0.1, 0.05, 0.1, -0.08, 0.3;  // constant body velocity and turn rate
  Vector6 eta0;
  eta0 << 1.0, 2.0, 3.0, 0.1, -0.2, 0.5;
  const auto f = [&](Scalar /*t*/, const Vector6& eta) -> Vector6 { return rov.etaDot(eta, nu); };
  const Vector3 v = nu.head<3>();
  const Vector3 omega = nu.tail<3>();
  const Scalar w = omega.norm();
  const Matrix3 r0 = core::rotationZyx(eta0[3], eta0[4], eta0[5]);
  const Scalar h = 1e-3;
  Vector6 eta = eta0;
  Scalar worst_pos_m = 0.0;
  Scalar worst_rot = 0.0;
  for (int i = 1; i <= 8000; ++i) {
    eta = rk4Step(f, static_cast<Scalar>(i - 1) * h, eta, h);
    if (i % 500 != 0) {
      continue;
    }
    const Scalar t = static_cast<Scalar>(i) * h;
    // R(t) = R₀ e^{S(ω)t}; p(t) = p₀ + R₀ ∫₀ᵗ e^{S(ω)s} ds v.
    const Matrix3 s = skew(omega);
    const Matrix3 integral = t * Matrix3::Identity() + (1.0 - std::cos(w * t)) / (w * w) * s +
                             (t - std::sin(w * t) / w) / (w * w) * s * s;
    const Vector3 p = eta0.head<3>() + r0 * integral * v;
    const Matrix3 r = r0 * expSkew(omega, t);
    const Matrix3 r_eta = core::rotationZyx(eta[3], eta[4], eta[5]);
    worst_pos_m = std::max(worst_pos_m, (eta.head<3>() - p).norm());
    worst_rot = std::max(worst_rot, (r_eta - r).norm());
  }
  std::printf("J(eta) vs closed form over 8 s (h = 1 ms): max position error %.3e m, rotation %.3e\n",
              worst_pos_m, worst_rot);
  EXPECT_LT(worst_pos_m, 1e-10);
  EXPECT_LT(worst_rot, 1e-10);
  // The attitude really moved through a large rotation.
  EXPECT_GT(w * 8.0, 2.5);
}

State12 plantDerivative(const BlueRov2Heavy& rov, const State12& x, const Vector6& tau,
                        const Vector3& current) {
  const Vector6 eta = x.head<6>();
  const Vector6 nu = x.tail<6>();
  State12 dx;
  dx.head<6>() = rov.etaDot(eta, nu);
  dx.tail<6>() = rov.nuDot(eta, nu, tau, current);
  return dx;
}

TEST(BlueRov2Heavy, NeutralDepthDriftFollowsNetWeightThroughMassAndDamping) {
  const BlueRov2Heavy rov;
  const Scalar net_n = rov.params().weight_n - rov.params().buoyancy_n;  // ≈ 0.982 N heavy
  const Vector3 no_current = Vector3::Zero();
  // Initial acceleration: ẇ = (W − B)/(m − Z_ẇ), nothing else moves.
  const Vector6 acc = rov.nuDot(Vector6::Zero(), Vector6::Zero(), Vector6::Zero(), no_current);
  EXPECT_NEAR(acc[2], net_n / 32.18, 1e-14);
  EXPECT_NEAR(acc[2], 0.030516, 1e-6);
  EXPECT_NEAR((acc - acc[2] * Vector6::Unit(2)).norm(), 0.0, 1e-15);

  const auto f = [&](Scalar /*t*/, const State12& x) -> State12 {
    return plantDerivative(rov, x, Vector6::Zero(), no_current);
  };
  State12 x = State12::Zero();
  const Scalar h = 1e-3;
  for (int i = 0; i < 100; ++i) {
    x = rk4Step(f, static_cast<Scalar>(i) * h, x, h);
  }
  // Early on only linear drag matters: z ≈ ½ a t² (1 − (33/32.18) t/3) at t = 0.1 s, within 0.1 %
  // (the series term of −Z_w/M₃₃ ≈ 1.03 1/s; quadratic drag enters at O(t⁴)).
  const Scalar t_early = 0.1;
  const Scalar z_series = 0.5 * acc[2] * t_early * t_early * (1.0 - (33.0 / 32.18) * t_early / 3.0);
  EXPECT_NEAR(x[2], z_series, 1e-3 * z_series);
  for (int i = 100; i < 60000; ++i) {
    x = rk4Step(f, static_cast<Scalar>(i) * h, x, h);
  }
  // Terminal sink rate: −(Z_w + Z_|w|w w) w = W − B ⇒ 190 w² + 33 w − (W − B) = 0.
  const Scalar w_terminal = (-33.0 + std::sqrt(33.0 * 33.0 + 4.0 * 190.0 * net_n)) / (2.0 * 190.0);
  std::printf("sink: a0 = %.6f m/s^2, terminal w = %.6f m/s (analytic %.6f), depth after 60 s %.4f m\n",
              acc[2], x[8], w_terminal, x[2]);
  EXPECT_NEAR(x[8], w_terminal, 1e-9);
  EXPECT_NEAR(w_terminal, 0.025896, 1e-6);
  EXPECT_GT(x[2], 1.4);  // sinks ≈ 1.5 m in a minute
  // Level attitude and no horizontal motion: the net weight acts through CO.
  EXPECT_LT(x.segment<2>(0).norm() + x.segment<3>(3).norm() + x.segment<2>(6).norm() + x.segment<3>(9).norm(),
            1e-12);
}

TEST(BlueRov2Heavy, SteadySurgeSpeedBalancesThrustAndDrag) {
  const BlueRov2Heavy rov;
  const Scalar thrust_n = 20.0;
  // −(X_u + X_|u|u u) u = X ⇒ 141 u² + 13.7 u − 20 = 0.
  const Scalar u = (-13.7 + std::sqrt(13.7 * 13.7 + 4.0 * 141.0 * thrust_n)) / (2.0 * 141.0);
  Vector6 nu = Vector6::Zero();
  nu[0] = u;
  Vector6 tau = rov.restoring(Vector6::Zero());
  tau[0] = thrust_n;
  EXPECT_LT(rov.nuDot(Vector6::Zero(), nu, tau, Vector3::Zero()).norm(), 1e-14);
}

}  // namespace
}  // namespace auv::sim
