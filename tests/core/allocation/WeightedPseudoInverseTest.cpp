// WeightedPseudoInverseTest.cpp — the unconstrained solver on its own: P is the weighted minimum-norm right
// inverse W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ at rank 6, the least-squares minimum-norm solution when failures drop the rank,
// zero outside the thruster set; the null basis spans null(B) over the set, W-orthonormal.
#include "core/allocation/WeightedPseudoInverse.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "AllocationTestLayouts.hpp"

namespace auv::core {
namespace {

ThrusterVector weights() {
  ThrusterVector w;
  w << 1.0, 2.0, 3.0, 4.0, 1.0, 0.5, 2.0, 1.5;  // cost Σ w_i f_i² [1/N²]
  return w;
}

TEST(WeightedPseudoInverse, IsTheWeightedMinimumNormRightInverseAtRankSix) {
  const EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
  const ThrusterVector w = weights();
  const ThrusterVector inv_sqrt_w = w.cwiseSqrt().cwiseInverse();
  PseudoInverse p;
  ASSERT_EQ(weightedPseudoInverse(b, inv_sqrt_w, firstThrustersMask(8), p), 6);
  const ThrusterVector w_inv = w.cwiseInverse();
  const Matrix6 g = b * w_inv.asDiagonal() * b.transpose();
  const PseudoInverse ref = w_inv.asDiagonal() * b.transpose() * g.inverse();
  EXPECT_LT((p - ref).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((b * p - Matrix6::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(WeightedPseudoInverse, RowsOutsideTheSetAreZeroAndRankDropsWithTheSet) {
  const EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
  const ThrusterVector inv_sqrt_w = ThrusterVector::Ones();
  PseudoInverse p;
  const ThrusterMask without_t3 = firstThrustersMask(8) & ~ThrusterMask{1U << 2U};
  EXPECT_EQ(weightedPseudoInverse(b, inv_sqrt_w, without_t3, p), 6);
  EXPECT_TRUE(p.row(2).isZero(0.0));
  EXPECT_LT((b * p - Matrix6::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // Both front horizontals out: X, Y, N from T3/T4 only → rank 5, and P is the least-squares minimum-norm
  // solution (the Moore–Penrose inverse of the remaining columns).
  const ThrusterMask rank5 = firstThrustersMask(8) & ~ThrusterMask{0x3U};
  EXPECT_EQ(weightedPseudoInverse(b, inv_sqrt_w, rank5, p), 5);
  EffectivenessMatrix b5 = b;
  b5.col(0).setZero();
  b5.col(1).setZero();
  const Eigen::MatrixXd ref = Eigen::MatrixXd(b5).completeOrthogonalDecomposition().pseudoInverse();
  EXPECT_LT((Eigen::MatrixXd(p) - ref).cwiseAbs().maxCoeff(), 1e-12);
}

// The contract holds for B with zero columns outside the set (see weightedNullBasis); the full set and T7
// out with its column zeroed.
TEST(WeightedPseudoInverse, NullBasisSpansNullSpaceWOrthonormal) {
  const ThrusterVector w = weights();
  const ThrusterVector inv_sqrt_w = w.cwiseSqrt().cwiseInverse();
  for (const ThrusterMask mask : {firstThrustersMask(8), firstThrustersMask(8) & ~ThrusterMask{1U << 6U}}) {
    EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (!inMask(mask, i)) {
        b.col(i).setZero();
      }
    }
    PseudoInverse p;
    static_cast<void>(weightedPseudoInverse(b, inv_sqrt_w, mask, p));
    NullBasis n;
    const int k = weightedNullBasis(b, inv_sqrt_w, mask, p, n);
    const int expected = (mask == firstThrustersMask(8)) ? 2 : 1;
    ASSERT_EQ(k, expected) << mask;
    for (int j = 0; j < k; ++j) {
      EXPECT_LT((b * n.col(j)).cwiseAbs().maxCoeff(), 1e-12) << mask << " col " << j;
      for (int i = 0; i < kMaxThrusters; ++i) {
        if (!inMask(mask, i)) {
          EXPECT_EQ(n(i, j), 0.0) << i;
        }
      }
      for (int l = 0; l < k; ++l) {
        EXPECT_NEAR(n.col(j).dot(w.asDiagonal() * n.col(l)), j == l ? 1.0 : 0.0, 1e-12);
      }
    }
    for (int j = k; j < n.cols(); ++j) {
      EXPECT_EQ(n.col(j), ThrusterVector::Zero());
    }
  }
  // Six thrusters: exactly actuated, no null space.
  const EffectivenessMatrix b6 = buildEffectiveness(test::sixThrusterCube());
  PseudoInverse p6;
  ASSERT_EQ(weightedPseudoInverse(b6, ThrusterVector::Ones(), firstThrustersMask(6), p6), 6);
  NullBasis n6;
  EXPECT_EQ(weightedNullBasis(b6, ThrusterVector::Ones(), firstThrustersMask(6), p6, n6), 0);
}

}  // namespace
}  // namespace auv::core
