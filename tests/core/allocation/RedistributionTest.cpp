// RedistributionTest.cpp — the redistributed pseudo-inverse stage: its free-set solve equals the weighted
// pseudo-inverse of the free columns on both fast paths (≥ 6 and < 6 free columns) and falls back to the SVD
// when the normal matrix is ill-conditioned; redistribute() stays in the box, leaves an inside solution
// alone, and matches a reference RPI written with a dynamic-size SVD (directly and through allocate()).
#include "core/allocation/Redistribution.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "AllocationTestLayouts.hpp"
#include "core/allocation/ControlAllocator.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"
#include "core/allocation/WrenchDirection.hpp"

namespace auv::core {
namespace {

ThrusterVector invSqrtWeights() {
  ThrusterVector w;
  w << 1.0, 2.0, 3.0, 4.0, 1.0, 0.5, 2.0, 1.5;  // cost Σ w_i f_i² [1/N²]
  return w.cwiseSqrt().cwiseInverse();
}

ThrusterVector pinvSolve(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w, ThrusterMask mask,
                         const Vector6& r) {
  PseudoInverse p;
  static_cast<void>(weightedPseudoInverse(b, inv_sqrt_w, mask, p));
  return p * r;
}

TEST(Redistribution, FreeSolveEqualsThePseudoInverseOfTheFreeColumns) {
  const EffectivenessMatrix b = buildEffectiveness(test::blueRov2Heavy());
  const ThrusterVector isw = invSqrtWeights();
  Vector6 r;
  r << 30.0, -15.0, 20.0, 1.5, -1.0, 2.0;  // [N, N m]
  // ≥ 6 free columns: the 6×6 normal matrix G = B_s B_sᵀ.
  for (const ThrusterMask free : {ThrusterMask{0xFFU}, ThrusterMask{0xBFU}, ThrusterMask{0xDBU}}) {
    const ThrusterVector f = weightedFreeSolve(b, isw, free, r);
    const ThrusterVector ref = pinvSolve(b, isw, free, r);
    EXPECT_LT((f - ref).cwiseAbs().maxCoeff(), 1e-10) << free;
    EXPECT_LT((b * f - r).cwiseAbs().maxCoeff(), 1e-10) << free;
  }
  // < 6 free columns: least squares through H = B_sᵀ B_s packed into the 8×8.
  for (const ThrusterMask free : {ThrusterMask{0x1FU}, ThrusterMask{0xA5U}, ThrusterMask{0x10U}}) {
    const ThrusterVector f = weightedFreeSolve(b, isw, free, r);
    const ThrusterVector ref = pinvSolve(b, isw, free, r);
    EXPECT_LT((f - ref).cwiseAbs().maxCoeff(), 1e-10) << free;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (!inMask(free, i)) {  // exactly 0 on the fast path, 0 to SVD rounding on the fallback [N]
        EXPECT_LT(std::abs(f(i)), 1e-15) << free << " thruster " << i;
      }
    }
  }
  EXPECT_EQ(weightedFreeSolve(b, isw, 0U, r), ThrusterVector::Zero());
}

// Two nearly parallel free columns make H = B_sᵀB_s ill-conditioned (λ ratio ~1e-12 < 1e-6): the solve must
// be the SVD pseudo-inverse itself, bit for bit.
TEST(Redistribution, IllConditionedFreeSetFallsBackToTheSvd) {
  EffectivenessMatrix b = EffectivenessMatrix::Zero();
  b.leftCols<6>() = Matrix6::Identity();
  b.col(6) = b.col(0);
  b(1, 6) = 1e-6;  // column 6 ≈ column 0
  b.col(7) = Vector6::Ones();
  const ThrusterVector isw = ThrusterVector::Ones();
  const ThrusterMask free = (1U << 0U) | (1U << 6U) | (1U << 2U);
  Vector6 r;
  r << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  EXPECT_EQ(weightedFreeSolve(b, isw, free, r), pinvSolve(b, isw, free, r));
}

TEST(Redistribution, InsideSolutionIsKeptAndResultStaysInTheBox) {
  const ThrusterLayout l = test::blueRov2Heavy();
  const EffectivenessMatrix b = buildEffectiveness(l);
  const ThrusterVector isw = ThrusterVector::Ones();
  PseudoInverse p;
  ASSERT_EQ(weightedPseudoInverse(b, isw, 0xFFU, p), 6);
  const ThrusterVector lo = ThrusterVector::Constant(-test::kT200ReverseN);
  const ThrusterVector hi = ThrusterVector::Constant(test::kT200ForwardN);
  Vector6 small;
  small << 5.0, 1.0, -2.0, 0.1, 0.0, 0.2;
  const ThrusterVector f_small = p * small;
  EXPECT_EQ(redistribute(b, isw, 0xFFU, kMaxThrusters, small, f_small, lo, hi), f_small);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  for (int k = 0; k < 500; ++k) {
    Vector6 tau;
    tau << u(rng), u(rng), u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
    for (const int iterations : {1, 3, kMaxThrusters}) {
      const ThrusterVector f = redistribute(b, isw, 0xFFU, iterations, tau, p * tau, lo, hi);
      ASSERT_TRUE(((f.array() >= lo.array()) && (f.array() <= hi.array())).all()) << k;
    }
  }
}

/// Redistributed pseudo-inverse written out with a dynamic-size SVD (unit weights; disabled thrusters never
/// free): fix every violating free thruster at its bound, re-solve the rest as a minimum-norm least-squares
/// problem, repeat. Returns the clamped result and the number of free thrusters at the last solve.
ThrusterVector referenceRpi(const ControlAllocator& a, const Vector6& tau, const ThrusterVector& lo,
                            const ThrusterVector& hi, int* last_free) {
  const EffectivenessMatrix& b = a.effectiveness();
  ThrusterVector f = a.unconstrainedThrust(tau);
  ThrusterVector fixed = ThrusterVector::Zero();
  std::array<bool, kMaxThrusters> is_free{};
  for (int i = 0; i < kMaxThrusters; ++i) {
    is_free[static_cast<std::size_t>(i)] = a.thrusterEnabled(i);
  }
  *last_free = a.activeCount();
  for (int it = 0; it < kMaxThrusters; ++it) {
    bool violated = false;
    for (int i = 0; i < kMaxThrusters; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (is_free[k] && (f(i) > hi(i) || f(i) < lo(i))) {
        fixed(i) = f(i) > hi(i) ? hi(i) : lo(i);
        is_free[k] = false;
        violated = true;
      }
    }
    if (!violated) {
      break;
    }
    std::vector<int> cols;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (is_free[static_cast<std::size_t>(i)]) {
        cols.push_back(i);
      }
    }
    *last_free = static_cast<int>(cols.size());
    if (cols.empty()) {
      f = fixed;
      break;
    }
    Eigen::MatrixXd bf(kDof, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t j = 0; j < cols.size(); ++j) {
      bf.col(static_cast<Eigen::Index>(j)) = b.col(cols[j]);
    }
    const Eigen::VectorXd r = tau - b * fixed;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(bf, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd y = svd.solve(r);
    f = fixed;
    for (std::size_t j = 0; j < cols.size(); ++j) {
      f(cols[j]) = y(static_cast<Eigen::Index>(j));
    }
  }
  return f.cwiseMax(lo).cwiseMin(hi);
}

// The stage itself against the reference, on the allocator's P, box and enabled set.
TEST(Redistribution, MatchesReferenceRpiDirectly) {
  ControlAllocator a;
  ASSERT_TRUE(a.init(test::quadraticHeavy(), AllocationParams{}));
  std::mt19937 rng(9);
  std::normal_distribution<double> nd(0.0, 1.0);
  double worst_n = 0.0;
  for (int k = 0; k < 1000; ++k) {
    Vector6 tau;
    for (int j = 0; j < kDof; ++j) {
      tau(j) = nd(rng) * (j < 3 ? 60.0 : 8.0);
    }
    ThrusterVector lo;
    ThrusterVector hi;
    a.thrustBounds(lo, hi);
    int last_free = 0;
    const ThrusterVector f_ref = referenceRpi(a, tau, lo, hi, &last_free);
    const ThrusterVector f_u = a.unconstrainedThrust(tau);
    const ThrusterVector f = redistribute(a.effectiveness(), ThrusterVector::Ones(), firstThrustersMask(8),
                                          kMaxThrusters, a.effectiveness() * f_u, f_u, lo, hi);
    worst_n = std::max(worst_n, (f - f_ref).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_n, 1e-9);
}

// Pins the redistribution stage through allocate(): wherever the reference RPI meets τ, allocate() must
// report kRedistributed with the same thrust (the later stages would otherwise hide a wrong RPI).
TEST(Redistribution, AllocateUsesItWhereItMeetsTheWrench) {
  int met = 0;
  int kept = 0;
  int kept_few_free = 0;  // last solve with < 6 free columns (column-rank branch)
  double worst_n = 0.0;
  for (const ThrusterLayout& layout : {test::blueRov2Heavy(), test::quadraticHeavy()}) {
    ControlAllocator a;
    ASSERT_TRUE(a.init(layout, AllocationParams{}));
    std::mt19937 rng(7);
    std::normal_distribution<double> nd(0.0, 1.0);
    for (int k = 0; k < 3000; ++k) {
      if (k == 1000 || k == 2000) {
        a.setThrusterEnabled(k == 1000 ? 2 : 5, false);  // then 7 and 6 thrusters: rank-6 and square cases
      }
      Vector6 tau;
      for (int j = 0; j < kDof; ++j) {
        tau(j) = nd(rng) * (j < 3 ? 60.0 : 8.0);
      }
      ThrusterVector lo;
      ThrusterVector hi;
      a.thrustBounds(lo, hi);
      const ThrusterVector f_u = a.unconstrainedThrust(tau);
      int last_free = 0;
      const ThrusterVector f_ref = referenceRpi(a, tau, lo, hi, &last_free);
      const bool outside = (f_u.array() < lo.array()).any() || (f_u.array() > hi.array()).any();
      const double tol = 1e-7 * std::max(1.0, scaledWrenchNorm(tau, a.characteristicLength()));
      const bool ref_met = scaledWrenchNorm(a.effectiveness() * f_ref - tau, a.characteristicLength()) <= tol;
      const AllocationResult r = a.allocate(tau);
      a.reset();
      if (outside && ref_met) {
        ++met;
        EXPECT_EQ(r.method, AllocationMethod::kRedistributed) << k;
        worst_n = std::max(worst_n, (r.thrust_n - f_ref).cwiseAbs().maxCoeff());
      } else if (r.method == AllocationMethod::kRedistributedBest) {
        // τ not met, RPI result kept: it must be the reference RPI, typically from < 6 free columns.
        ++kept;
        kept_few_free += last_free < kDof ? 1 : 0;
        worst_n = std::max(worst_n, (r.thrust_n - f_ref).cwiseAbs().maxCoeff());
      }
    }
  }
  std::cout << "  RPI met τ in " << met << " of 6000, RPI kept as best in " << kept << " (" << kept_few_free
            << " from < 6 free columns), worst |Δf| " << worst_n << " N\n";
  EXPECT_GT(met, 100);
  EXPECT_GT(kept_few_free, 20);
  EXPECT_LT(worst_n, 1e-9);
}

}  // namespace
}  // namespace auv::core
