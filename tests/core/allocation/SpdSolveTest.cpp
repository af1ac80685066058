// SpdSolveTest.cpp — the Cholesky solve of the redistribution stage on its own: it solves well-conditioned
// SPD systems to round-off, a system packed into the fixed size with unit pivots equals the small system,
// and it refuses matrices that are not positive definite, too ill-conditioned or not finite.
#include "core/allocation/SpdSolve.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>

namespace auv::core {
namespace {

using Matrix8 = Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>;

/// AᵀA + shift·I for a random A: SPD with λ_min ≥ shift.
Matrix6 randomSpd(std::mt19937_64& rng, Scalar shift) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Matrix6 a;
  for (int i = 0; i < kDof; ++i) {
    for (int j = 0; j < kDof; ++j) {
      a(i, j) = nd(rng);
    }
  }
  return a.transpose() * a + shift * Matrix6::Identity();
}

TEST(SpdSolve, SolvesWellConditionedSystemsToRoundOff) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Matrix6 m = randomSpd(rng, 1.0);
    Vector6 rhs;
    for (int i = 0; i < kDof; ++i) {
      rhs(i) = nd(rng);
    }
    Vector6 x = Vector6::Zero();
    ASSERT_TRUE(conditionedSpdSolve<kDof>(m, rhs, m.trace(), 0, 1e-6, x)) << k;
    const Vector6 ref = m.llt().solve(rhs);
    EXPECT_LT((x - ref).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + ref.cwiseAbs().maxCoeff())) << k;
    EXPECT_LT((m * x - rhs).cwiseAbs().maxCoeff(), 1e-10) << k;
  }
}

// A 5×5 system in the top-left of an 8×8 with three decoupled unit pivots: the same x, and the conditioning
// test sees the 5×5 block only (pad = 3).
TEST(SpdSolve, PaddedSystemEqualsTheSmallSystem) {
  std::mt19937_64 rng(11);
  const Matrix6 m6 = randomSpd(rng, 0.5);
  const Eigen::Matrix<Scalar, 5, 5> m5 = m6.topLeftCorner<5, 5>();
  Matrix8 m8 = Matrix8::Identity();
  m8.topLeftCorner<5, 5>() = m5;
  ThrusterVector rhs = ThrusterVector::Zero();
  rhs.head<5>() << 1.0, -2.0, 0.5, 3.0, -1.5;
  ThrusterVector x = ThrusterVector::Zero();
  ASSERT_TRUE(conditionedSpdSolve<kMaxThrusters>(m8, rhs, m5.trace(), 3, 1e-6, x));
  const Eigen::Matrix<Scalar, 5, 1> ref = m5.llt().solve(rhs.head<5>());
  EXPECT_LT((x.head<5>() - ref).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(x.tail<3>().isZero(0.0));
}

TEST(SpdSolve, RefusesIndefiniteIllConditionedAndNonFinite) {
  Vector6 x = Vector6::Zero();
  const Vector6 rhs = Vector6::Ones();
  Matrix6 indefinite = Matrix6::Identity();
  indefinite(3, 3) = -1.0;
  EXPECT_FALSE(conditionedSpdSolve<kDof>(indefinite, rhs, indefinite.trace(), 0, 1e-6, x));
  Matrix6 singular = Matrix6::Identity();
  singular(5, 5) = 0.0;
  EXPECT_FALSE(conditionedSpdSolve<kDof>(singular, rhs, singular.trace(), 0, 1e-6, x));
  // λ ratio 1e-8 < 1e-6: positive definite but refused (the caller then uses the SVD).
  Matrix6 ill = Matrix6::Identity();
  ill(0, 0) = 1e8;
  EXPECT_FALSE(conditionedSpdSolve<kDof>(ill, rhs, ill.trace(), 0, 1e-6, x));
  // The same matrix passes a looser bound: the refusal is the conditioning test, not the factorisation.
  EXPECT_TRUE(conditionedSpdSolve<kDof>(ill, rhs, ill.trace(), 0, 1e-10, x));
  EXPECT_NEAR(x(0), 1e-8, 1e-22);
  EXPECT_EQ(x(1), 1.0);
  Matrix6 nan = Matrix6::Identity();
  nan(2, 2) = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_FALSE(conditionedSpdSolve<kDof>(nan, rhs, 6.0, 0, 1e-6, x));
  Vector6 bad_rhs = rhs;
  bad_rhs(4) = std::numeric_limits<Scalar>::infinity();
  EXPECT_FALSE(conditionedSpdSolve<kDof>(Matrix6::Identity(), bad_rhs, 6.0, 0, 1e-6, x));
}

}  // namespace
}  // namespace auv::core
