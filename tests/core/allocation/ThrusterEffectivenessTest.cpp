// ThrusterEffectivenessTest.cpp — B for the BlueROV2 Heavy against the rows printed in
// docs/bluerov2-heavy.md §2.5/§3, masked rank, layout validation, and that the fixed-size decompositions the
// allocator uses do not touch the heap (Eigen's runtime no-malloc switch, defined for this TU).
// Release builds define NDEBUG, which would silence eigen_assert and with it the no-malloc check.
#undef NDEBUG
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include "core/allocation/ThrusterEffectiveness.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "AllocationTestLayouts.hpp"

namespace auv::core {
namespace {

TEST(ThrusterEffectiveness, BlueRov2HeavyMatchesReference) {
  const EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
  // docs/bluerov2-heavy.md §2.5 moment rows (K, M, N) per thruster, and the §3 matrix (4 printed digits).
  const double k[8] = {0.0601, -0.0601, 0.0601, -0.0601, -0.218, 0.218, -0.218, 0.218};
  const double m[8] = {0.0601, 0.0601, -0.0601, -0.0601, 0.12, 0.12, -0.12, -0.12};
  const double n[8] = {-0.1888, 0.1888, 0.1888, -0.1888, 0.0, 0.0, 0.0, 0.0};
  const double x[8] = {0.707, 0.707, -0.707, -0.707, 0, 0, 0, 0};
  const double y[8] = {-0.707, 0.707, -0.707, 0.707, 0, 0, 0, 0};
  const double z[8] = {0, 0, 0, 0, -1, -1, -1, -1};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(b(0, i), x[i], 5e-4) << i;
    EXPECT_NEAR(b(1, i), y[i], 5e-4) << i;
    EXPECT_NEAR(b(2, i), z[i], 1e-15) << i;
    EXPECT_NEAR(b(3, i), k[i], 5e-5) << i;
    EXPECT_NEAR(b(4, i), m[i], 5e-5) << i;
    EXPECT_NEAR(b(5, i), n[i], 5e-5) << i;
  }
}

TEST(ThrusterEffectiveness, ColumnsBeyondCountAreZero) {
  ThrusterLayout l = test::blueRov2Heavy();
  l.count = 5;
  const EffectivenessMatrix b = buildEffectiveness(l);
  EXPECT_EQ(b.rightCols<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(b.col(4).norm(), 0.0);
}

TEST(ThrusterEffectiveness, MaskedRank) {
  const EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
  EXPECT_EQ(effectivenessRank(b, firstThrustersMask(8)), 6);
  EXPECT_EQ(effectivenessRank(b, firstThrustersMask(8) & ~1U), 6);  // any one removed
  EXPECT_EQ(effectivenessRank(b, 0x0FU), 3);                        // horizontals: X Y N
  EXPECT_EQ(effectivenessRank(b, 0xF0U), 3);                        // verticals: Z K M
  EXPECT_EQ(effectivenessRank(b, 0U), 0);
  EXPECT_EQ(firstThrustersMask(3), 0x7U);
}

TEST(ThrusterEffectiveness, LayoutValidation) {
  ThrusterLayout l = test::blueRov2Heavy();
  EXPECT_TRUE(layoutValid(l));
  EXPECT_NEAR(rmsLeverArm(l), 0.2300, 1e-4);
  l.thrusters[2].direction = Vector3(1.0, 1.0, 0.0);  // not unit
  EXPECT_FALSE(layoutValid(l));
  l = test::blueRov2Heavy();
  l.thrusters[7].max_reverse_thrust_n = 0.0;
  EXPECT_FALSE(layoutValid(l));
  l = test::blueRov2Heavy();
  l.count = 0;
  EXPECT_FALSE(layoutValid(l));
}

// The allocator's decompositions are fixed-size; with the no-malloc switch any heap use would assert.
TEST(ThrusterEffectiveness, FixedSizeDecompositionsDoNotAllocate) {
  // The decompositions the core uses (ThrusterEffectiveness.hpp, ControlAllocator.cpp): the square 8×8
  // Jacobi SVD without QR preconditioner of [B; 0], and the 3×3 LU of the vertex search.
  const EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
  const SquareEffectivenessMatrix padded = padToSquare(b);
  Eigen::internal::set_is_malloc_allowed(false);
  const EffectivenessSvd svd(padded, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const int rank = effectivenessRank(b, firstThrustersMask(8));
  const Matrix3 a = Matrix3::Identity() * 2.0;
  const Vector3 sol = a.partialPivLu().solve(Vector3::Ones());
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(rank, 6);
  EXPECT_GT(svd.singularValues()(5), 0.1);
  // The two zero rows add two singular values that are zero to rounding (3.7e-34 measured), sorted last.
  EXPECT_LT(svd.singularValues()(6), 1e-12 * svd.singularValues()(0));
  EXPECT_LT(svd.singularValues()(7), 1e-12 * svd.singularValues()(0));
  EXPECT_DOUBLE_EQ(sol(0), 0.5);
  // The non-zero singular values are those of B: the square roots of the eigenvalues of B Bᵀ (6×6).
  const Eigen::Matrix<double, kDof, kDof> bbt = b * b.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kDof, kDof>> eig(bbt);
  for (int i = 0; i < kDof; ++i) {
    const double sigma = std::sqrt(eig.eigenvalues()(kDof - 1 - i));  // eigenvalues ascend, σ descend
    EXPECT_NEAR(svd.singularValues()(i), sigma, 1e-9 * svd.singularValues()(0));
  }
}

// The switch is live: a dynamic allocation under it must trip (death test, so the assert is observed).
TEST(ThrusterEffectivenessDeathTest, NoMallocSwitchIsLive) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd big(50, 50);
        big.setZero();
      },
      "");
}

}  // namespace
}  // namespace auv::core
