// KinematicsTest.cpp — J(η) against Fossen's closed forms and a finite rotation; angle wrapping.
#include "core/Kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "../support/SameBits.hpp"
namespace auv::core {
namespace {

constexpr Scalar kPi = std::numbers::pi_v<Scalar>;

using auv::test::sameBits;

TEST(KinematicsTest, RotationIsOrthonormalWithUnitDeterminant) {
  const Matrix3 r = rotationZyx(0.3, -0.4, 2.5);
  EXPECT_LT((r.transpose() * r - Matrix3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
}

TEST(KinematicsTest, RotationIsYawThenPitchThenRoll) {
  const Scalar phi = 0.2;
  const Scalar theta = -0.3;
  const Scalar psi = 1.1;
  const Matrix3 expected =
      (Eigen::AngleAxisd(psi, Vector3::UnitZ()) * Eigen::AngleAxisd(theta, Vector3::UnitY()) *
       Eigen::AngleAxisd(phi, Vector3::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((rotationZyx(phi, theta, psi) - expected).norm(), 1e-14);
}

TEST(KinematicsTest, EulerRateTransformMatchesFiniteRotation) {
  // Rotate a small body-rate step ω·h and compare the Euler-angle change with T(φ,θ)·ω·h.
  const Vector3 angles(0.25, 0.35, -0.8);
  const Vector3 omega(0.3, -0.2, 0.5);
  const Scalar h = 1e-6;
  const Matrix3 r0 = rotationZyx(angles[0], angles[1], angles[2]);
  const Matrix3 r1 = r0 * Eigen::AngleAxisd(omega.norm() * h, omega.normalized()).toRotationMatrix();
  const Scalar theta1 = -std::asin(r1(2, 0));
  const Scalar phi1 = std::atan2(r1(2, 1), r1(2, 2));
  const Scalar psi1 = std::atan2(r1(1, 0), r1(0, 0));
  const Vector3 rate_fd = (Vector3(phi1, theta1, psi1) - angles) / h;
  const Vector3 rate = eulerRateTransform(angles[0], angles[1]) * omega;
  EXPECT_LT((rate_fd - rate).norm(), 1e-5);
}

TEST(KinematicsTest, JacobianIsBlockDiagonal) {
  Vector6 eta;
  eta << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;
  const Matrix6 j = jacobian(eta);
  EXPECT_EQ((j.topRightCorner<3, 3>().norm()), 0.0);
  EXPECT_EQ((j.bottomLeftCorner<3, 3>().norm()), 0.0);
  EXPECT_DOUBLE_EQ(j(5, 4), std::sin(0.1) / std::cos(0.2));
}

TEST(KinematicsTest, EtaDotEqualsJacobianTimesNu) {
  Vector6 eta;
  eta << 1.0, -2.0, 3.0, 0.3, -0.7, 2.9;
  Vector6 nu;
  nu << 0.5, -0.2, 0.1, 0.03, -0.02, 0.07;
  const Vector6 expected = jacobian(eta) * nu;
  EXPECT_LT((etaDot(eta, nu) - expected).norm(), 1e-15 * (1.0 + expected.norm()));
}

TEST(KinematicsTest, EulerTrigFormsGiveTheBitsOfTheAngleForms) {
  // The simulator evaluates sin and cos once per pose and shares them (EulerTrig): same bits required.
  for (const Scalar theta : {-0.7, 0.0, kPi / 2.0}) {
    Vector6 eta;
    eta << 1.0, -2.0, 3.0, 0.3, theta, 2.9;
    Vector6 nu;
    nu << 0.5, -0.2, 0.1, 0.03, -0.02, 0.07;
    const EulerTrig trig = eulerTrig(eta);
    EXPECT_EQ(trig.sth, std::sin(theta));
    EXPECT_EQ(trig.cth, std::cos(theta));
    EXPECT_TRUE(sameBits(rotationZyx(trig), rotationZyx(eta[kRoll], eta[kPitch], eta[kYaw])));
    EXPECT_TRUE(sameBits(eulerRateTransform(trig), eulerRateTransform(eta[kRoll], eta[kPitch])));
    EXPECT_TRUE(sameBits(etaDot(trig, nu), etaDot(eta, nu)));
  }
}

TEST(KinematicsTest, EulerRateTransformStaysFiniteAtPitchSingularity) {
  const Matrix3 t = eulerRateTransform(0.1, kPi / 2.0);
  EXPECT_TRUE(t.allFinite());
}

TEST(KinematicsTest, WrapAngleRangeIsHalfOpen) {
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3.0 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.1 - 4.0 * kPi), -0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(kPi - 1e-3 - (-kPi + 1e-3)), -2e-3, 1e-12);  // error across ±π is short
}

TEST(KinematicsTest, WrapAngleGivesTheBitsOfRemainderAndFold) {
  // Inside (−π, π) wrapAngle skips the libm call: the bits must still be those of remainder() and the fold.
  const auto reference = [](Scalar a) {
    Scalar w = std::remainder(a, 2.0 * kPi);
    return w <= -kPi ? w + 2.0 * kPi : w;
  };
  std::vector<Scalar> angles{0.0,
                             -0.0,
                             kPi,
                             -kPi,
                             std::nextafter(kPi, 0.0),
                             std::nextafter(-kPi, 0.0),
                             1e-300,
                             -1e-300,
                             2.0 * kPi,
                             1e6,
                             std::numeric_limits<Scalar>::quiet_NaN()};
  std::mt19937_64 rng(5U);
  std::uniform_real_distribution<Scalar> wide(-10.0, 10.0);
  for (int i = 0; i < 10000; ++i) {
    angles.push_back(wide(rng));
  }
  for (const Scalar a : angles) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(wrapAngle(a)), std::bit_cast<std::uint64_t>(reference(a))) << a;
  }
}

// e = ηd − η: roll and yaw take the short way round ±π; x, y, z and pitch are plain differences.
TEST(KinematicsTest, TrackingErrorWrapsRollAndYawOnly) {
  Vector6 eta_d;
  eta_d << 10.0, -2.0, 30.0, kPi - 0.1, 0.4, kPi - 0.05;  // [m, rad]
  Vector6 eta;
  eta << -5.0, 1.0, 2.0, -kPi + 0.1, -0.3, -kPi + 0.05;
  const Vector6 e = trackingError(eta_d, eta);
  EXPECT_EQ(e[kX], 15.0);
  EXPECT_EQ(e[kY], -3.0);
  EXPECT_EQ(e[kZ], 28.0);
  EXPECT_NEAR(e[kRoll], -0.2, 1e-12);  // not 2π − 0.2
  EXPECT_EQ(e[kPitch], 0.4 - -0.3);    // never wrapped
  EXPECT_NEAR(e[kYaw], -0.1, 1e-12);
  // Bit for bit the expression the controllers used to write out.
  Vector6 by_hand = eta_d - eta;
  by_hand[kRoll] = wrapAngle(by_hand[kRoll]);
  by_hand[kYaw] = wrapAngle(by_hand[kYaw]);
  EXPECT_EQ(e, by_hand);
}

}  // namespace
}  // namespace auv::core
