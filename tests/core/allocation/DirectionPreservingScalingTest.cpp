// DirectionPreservingScalingTest.cpp — the LP vertex search on its own: it finds the largest α ∈ [0, 1] with
// α·τ_r attainable inside the box (closed form without a null space; no sampled null-space point does
// better with one), keeps the direction exactly, meets an attainable τ_r, and reports infeasible boxes.
#include "core/allocation/DirectionPreservingScaling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "AllocationTestLayouts.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"
#include "core/allocation/WrenchDirection.hpp"

namespace auv::core {
namespace {

struct Solver {
  EffectivenessMatrix b;
  PseudoInverse p;
  NullBasis n;
  int nullity = 0;
  ThrusterMask mask = 0U;
};

Solver solver(const ThrusterLayout& l) {
  Solver s;
  s.b = buildEffectiveness(l);
  s.mask = firstThrustersMask(l.count);
  static_cast<void>(weightedPseudoInverse(s.b, ThrusterVector::Ones(), s.mask, s.p));
  s.nullity = weightedNullBasis(s.b, ThrusterVector::Ones(), s.mask, s.p, s.n);
  return s;
}

/// Largest α ∈ [0, 1] with lo ≤ α·f + c ≤ hi over the first `count` entries, −1 if none.
double maxAlphaFor(const ThrusterVector& f, const ThrusterVector& c, const ThrusterVector& lo,
                   const ThrusterVector& hi, int count) {
  double a_lo = 0.0;
  double a_hi = 1.0;
  for (int i = 0; i < count; ++i) {
    if (std::abs(f(i)) < 1e-15) {
      if (c(i) < lo(i) || c(i) > hi(i)) {
        return -1.0;
      }
      continue;
    }
    const double t1 = (lo(i) - c(i)) / f(i);
    const double t2 = (hi(i) - c(i)) / f(i);
    a_lo = std::max(a_lo, std::min(t1, t2));
    a_hi = std::min(a_hi, std::max(t1, t2));
  }
  return a_lo <= a_hi ? a_hi : -1.0;
}

TEST(DirectionPreservingScaling, WithoutNullSpaceItIsTheClosedFormScale) {
  const ThrusterLayout l = test::sixThrusterCube();
  const Solver s = solver(l);
  ASSERT_EQ(s.nullity, 0);
  const ThrusterVector lo = (ThrusterVector() << -20, -20, -20, -20, -20, -20, 0, 0).finished();  // [N]
  const ThrusterVector hi = (ThrusterVector() << 30, 30, 30, 30, 30, 30, 0, 0).finished();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  for (int k = 0; k < 300; ++k) {
    Vector6 tau;
    tau << u(rng), u(rng), u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
    const ThrusterVector f_u = s.p * tau;
    ThrusterVector f = ThrusterVector::Constant(99.0);
    ASSERT_TRUE(maxDirectionPreservingScale(f_u, s.n, s.nullity, s.mask, lo, hi, f)) << k;
    const double alpha = maxAlphaFor(f_u, ThrusterVector::Zero(), lo, hi, 6);
    EXPECT_LT((f - alpha * f_u).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

TEST(DirectionPreservingScaling, NoSampledNullSpacePointScalesFurther) {
  const ThrusterLayout l = test::blueRov2Heavy();
  const Solver s = solver(l);
  ASSERT_EQ(s.nullity, 2);
  const ThrusterVector lo = ThrusterVector::Constant(-test::kT200ReverseN);
  const ThrusterVector hi = ThrusterVector::Constant(test::kT200ForwardN);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> force(-400.0, 400.0);  // [N], beyond the ~180 N attainable
  std::uniform_real_distribution<double> moment(-40.0, 40.0);   // [N m]
  std::uniform_real_distribution<double> zu(-60.0, 60.0);       // null-space coordinate [N]
  int beyond_uniform = 0;
  for (int k = 0; k < 200; ++k) {
    Vector6 tau;
    tau << force(rng), force(rng), force(rng), moment(rng), moment(rng), moment(rng);
    const ThrusterVector f_u = s.p * tau;
    const Vector6 tau_r = s.b * f_u;
    ThrusterVector f;
    ASSERT_TRUE(maxDirectionPreservingScale(f_u, s.n, s.nullity, s.mask, lo, hi, f)) << k;
    ASSERT_TRUE(((f.array() >= lo.array()) && (f.array() <= hi.array())).all()) << k;
    const Vector6 w = s.b * f;
    EXPECT_LT(wrenchDirectionErrorRad(tau_r, w, 0.23), 1e-9) << k;
    const double alpha = w.dot(tau_r) / tau_r.squaredNorm();
    // Uniform scaling of f_u alone (z = 0) is one feasible point; the vertex search must do at least as well.
    const double uniform = maxAlphaFor(f_u, ThrusterVector::Zero(), lo, hi, 8);
    EXPECT_GE(alpha, uniform - 1e-9) << k;
    beyond_uniform += alpha > uniform + 1e-6 ? 1 : 0;
    for (int j = 0; j < 2000; ++j) {
      const ThrusterVector c = zu(rng) * s.n.col(0) + zu(rng) * s.n.col(1);
      ASSERT_LE(maxAlphaFor(f_u, c, lo, hi, 8), alpha + 1e-9) << k << " sample " << j;
    }
  }
  EXPECT_GT(beyond_uniform, 50);  // the null space buys length in most saturated cases
}

TEST(DirectionPreservingScaling, AttainableWrenchIsMetExactly) {
  const Solver s = solver(test::blueRov2Heavy());
  const ThrusterVector lo = ThrusterVector::Constant(-test::kT200ReverseN);
  const ThrusterVector hi = ThrusterVector::Constant(test::kT200ForwardN);
  ThrusterVector inside;
  inside << 50.0, -39.0, 10.0, 45.0, -30.0, 20.0, 51.0, -5.0;  // near the limits [N]
  const Vector6 tau = s.b * inside;
  ThrusterVector f;
  ASSERT_TRUE(maxDirectionPreservingScale(s.p * tau, s.n, s.nullity, s.mask, lo, hi, f));
  EXPECT_LT((s.b * f - tau).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(DirectionPreservingScaling, InfeasibleBoxIsReported) {
  const Solver s = solver(test::blueRov2Heavy());
  // Rate windows pinned away from zero: every thruster must give exactly 5 N, which no multiple of this τ
  // (α = 0 included) can be.
  const ThrusterVector pinned = ThrusterVector::Constant(5.0);
  Vector6 tau;
  tau << 100.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  ThrusterVector f = ThrusterVector::Constant(-7.0);
  EXPECT_FALSE(maxDirectionPreservingScale(s.p * tau, s.n, s.nullity, s.mask, pinned, pinned, f));
  EXPECT_EQ(f, ThrusterVector::Constant(-7.0));  // untouched
}

}  // namespace
}  // namespace auv::core
