// DirectionPreservingScalingEquivalenceTest.cpp — the dual simplex + certificate of
// DirectionPreservingScaling.cpp against the vertex enumeration it replaces (ReferenceVertexScaling.hpp,
// the former implementation verbatim): same feasibility answer and the same thrust vector, bit for bit, on
// random and structured cases — BlueROV2 Heavy and its quadratic variant, random 8-thruster geometries,
// thrusters out (nullity 2, 1, 0), random weights, static limits and rate windows (some excluding 0 or
// every multiple of τ), wrenches from inside the attainable set to far beyond it, axis-aligned wrenches on
// the symmetric layout (degenerate optima), and slowly varying wrench sequences with the warm start carried
// from call to call as the allocator does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "AllocationTestLayouts.hpp"
#include "ReferenceVertexScaling.hpp"
#include "core/allocation/DirectionPreservingScaling.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"

namespace auv::core {

namespace {

struct Problem {
  EffectivenessMatrix b;
  PseudoInverse p;
  NullBasis n;
  int nullity = 0;
  ThrusterMask mask = 0U;
};

Problem problem(const ThrusterLayout& l, const ThrusterVector& inv_sqrt_w, ThrusterMask mask) {
  Problem s;
  s.b = buildEffectiveness(l);
  s.mask = mask;
  static_cast<void>(weightedPseudoInverse(s.b, inv_sqrt_w, mask, s.p));
  s.nullity = weightedNullBasis(s.b, inv_sqrt_w, mask, s.p, s.n);
  return s;
}

ThrusterLayout randomLayout(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ThrusterLayout l = test::blueRov2Heavy(ThrustCurveKind::kQuadratic);
  for (int i = 0; i < 8; ++i) {
    ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    t.position_m = Vector3(0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng));
    Vector3 d(u(rng), u(rng), u(rng));
    t.direction = d.normalized();
  }
  return l;
}

struct Tally {
  int cases = 0;
  int feasible = 0;
  int certified = 0;
  int enumerated = 0;
  int enumerated_infeasible = 0;
  int pivots_max = 0;
  int subset_rows_max = 0;
};

/// One comparison: reference vs the fast path (with `warm`) vs the enumeration-only entry point.
void expectSame(const ThrusterVector& f_u, const Problem& s, const ThrusterVector& lo,
                const ThrusterVector& hi, ScalingWarmStart& warm, Tally& tally, const char* what, int k) {
  ThrusterVector f_ref = ThrusterVector::Constant(-123.0);
  ThrusterVector f_new = ThrusterVector::Constant(-123.0);
  ThrusterVector f_enum = ThrusterVector::Constant(-123.0);
  const bool ok_ref = test::referenceMaxDirectionPreservingScale(f_u, s.n, s.nullity, s.mask, lo, hi, f_ref);
  const bool ok_new = maxDirectionPreservingScale(f_u, s.n, s.nullity, s.mask, lo, hi, f_new, &warm);
  const bool ok_enum = maxDirectionPreservingScaleEnumerated(f_u, s.n, s.nullity, s.mask, lo, hi, f_enum);
  ++tally.cases;
  tally.feasible += ok_ref ? 1 : 0;
  tally.certified +=
      (warm.last_path == ScalingPath::kCertified || warm.last_path == ScalingPath::kInfeasible) ? 1 : 0;
  tally.enumerated += warm.last_path == ScalingPath::kEnumerated ? 1 : 0;
  tally.enumerated_infeasible += (warm.last_path == ScalingPath::kEnumerated && !ok_ref) ? 1 : 0;
  tally.pivots_max = std::max(tally.pivots_max, warm.last_pivots);
  if (warm.last_path == ScalingPath::kCertified) {
    tally.subset_rows_max = std::max(tally.subset_rows_max, warm.last_subset_rows);
  }
  ASSERT_EQ(ok_new, ok_ref) << what << " case " << k;
  ASSERT_EQ(ok_enum, ok_ref) << what << " case " << k;
  // Bit-identical thrust (and so the same α and z): the certified path runs the reference arithmetic on the
  // certified rows.
  ASSERT_EQ(std::memcmp(f_new.data(), f_ref.data(), sizeof(Scalar) * kMaxThrusters), 0)
      << what << " case " << k << " path " << static_cast<int>(warm.last_path) << "\nnew "
      << f_new.transpose() << "\nref " << f_ref.transpose();
  ASSERT_EQ(std::memcmp(f_enum.data(), f_ref.data(), sizeof(Scalar) * kMaxThrusters), 0) << what << " " << k;
}

void report(const char* what, const Tally& t) {
  std::printf(
      "[ %s ] %d cases, %d feasible, %d certified, %d enumerated (%d of them infeasible), max pivots %d, max "
      "|R| %d\n",
      what, t.cases, t.feasible, t.certified, t.enumerated, t.enumerated_infeasible, t.pivots_max,
      t.subset_rows_max);
}

/// Boxes: 0 = static asymmetric limits, 1 = rate windows around a random previous thrust (0 not always
/// inside), 2 = a few thrusters pinned (lo = hi), 3 = narrow windows (often no multiple of τ fits).
void randomBox(std::mt19937_64& rng, int kind, ThrusterVector& lo, ThrusterVector& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < kMaxThrusters; ++i) {
    const double lo_s = -(25.0 + 20.0 * u(rng));
    const double hi_s = 35.0 + 20.0 * u(rng);
    lo(i) = lo_s;
    hi(i) = hi_s;
    if (kind == 1 || kind == 3) {
      const double prev = lo_s + (hi_s - lo_s) * u(rng);
      const double step = kind == 1 ? 2.0 + 20.0 * u(rng) : 0.5 + 2.0 * u(rng);
      lo(i) = std::max(lo_s, prev - step);
      hi(i) = std::min(hi_s, prev + step);
    } else if (kind == 2 && u(rng) < 0.2) {
      const double v = lo_s + (hi_s - lo_s) * u(rng);
      lo(i) = v;
      hi(i) = v;
    }
  }
}

Vector6 randomWrench(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6 tau;
  tau << 100.0 * u(rng), 100.0 * u(rng), 100.0 * u(rng), 15.0 * u(rng), 15.0 * u(rng), 15.0 * u(rng);
  return scale * tau;
}

TEST(DirectionPreservingScalingEquivalence, RandomCasesOnEveryLayoutAndNullity) {
  std::mt19937_64 rng(20260101);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Tally total;
  for (int layout_case = 0; layout_case < 24; ++layout_case) {
    ThrusterLayout l;
    if (layout_case % 3 == 0) {
      l = test::blueRov2Heavy();
    } else if (layout_case % 3 == 1) {
      l = test::quadraticHeavy();
    } else {
      l = randomLayout(rng);
    }
    // Thrusters out: none (nullity 2), one (1) or two (0), where the rest keeps rank 6.
    ThrusterMask mask = firstThrustersMask(8);
    const int out = (layout_case / 3) % 3;
    for (int o = 0; o < out; ++o) {
      const int idx = static_cast<int>(u(rng) * 8.0) % 8;
      mask &= ~(ThrusterMask{1U} << static_cast<unsigned>(idx));
    }
    ThrusterVector inv_sqrt_w = ThrusterVector::Ones();
    if (layout_case >= 12) {
      for (int i = 0; i < 8; ++i) {
        inv_sqrt_w(i) = 0.5 + u(rng);
      }
    }
    const EffectivenessMatrix bm = buildEffectiveness(l);
    if (effectivenessRank(bm, mask) < kDof) {
      mask = firstThrustersMask(8);
    }
    const Problem s = problem(l, inv_sqrt_w, mask);
    Tally t;
    ScalingWarmStart warm;
    for (int k = 0; k < 1600; ++k) {
      ThrusterVector lo;
      ThrusterVector hi;
      randomBox(rng, k % 4, lo, hi);
      const double scale = k % 5 == 0 ? 0.3 + u(rng) : 1.0 + 9.0 * u(rng);
      const Vector6 tau = randomWrench(rng, scale);
      warm.use_warm_start = (k % 7) != 0;
      expectSame(s.p * tau, s, lo, hi, warm, t, "random", k);
      if (HasFatalFailure()) {
        return;
      }
    }
    total.cases += t.cases;
    total.feasible += t.feasible;
    total.certified += t.certified;
    total.enumerated += t.enumerated;
    total.enumerated_infeasible += t.enumerated_infeasible;
    total.pivots_max = std::max(total.pivots_max, t.pivots_max);
    total.subset_rows_max = std::max(total.subset_rows_max, t.subset_rows_max);
  }
  report("random", total);
  EXPECT_GE(total.cases, 10000);
  // The fast path is the rule (all of them here when this was written): a pivot rule or certificate that got
  // worse shows here even where the fallback keeps the answer right.
  EXPECT_GE(total.certified, total.cases * 99 / 100);
}

TEST(DirectionPreservingScalingEquivalence, StructuredAndDegenerateCases) {
  // Axis-aligned and symmetric wrenches on the symmetric BlueROV2 layout, wrenches exactly attainable at the
  // limits (α* = 1 on a face), f_u with exact zeros, symmetric boxes.
  const ThrusterLayout layouts[3] = {test::blueRov2Heavy(), test::quadraticHeavy(), test::sixThrusterCube()};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Tally t;
  for (const ThrusterLayout& l : layouts) {
    const ThrusterMask all = firstThrustersMask(l.count);
    for (int out = -1; out < l.count; ++out) {
      ThrusterMask mask = all;
      if (out >= 0) {
        mask &= ~(ThrusterMask{1U} << static_cast<unsigned>(out));
      }
      if (effectivenessRank(buildEffectiveness(l), mask) < kDof) {
        continue;
      }
      const Problem s = problem(l, ThrusterVector::Ones(), mask);
      ThrusterVector lo = ThrusterVector::Constant(-test::kT200ReverseN);
      ThrusterVector hi = ThrusterVector::Constant(test::kT200ForwardN);
      ScalingWarmStart warm;
      int k = 0;
      for (int axis = 0; axis < 6; ++axis) {
        for (double mag : {10.0, 100.0, 150.0, 400.0, 2000.0}) {
          for (int sign = -1; sign <= 1; sign += 2) {
            Vector6 tau = Vector6::Zero();
            tau(axis) = sign * mag * (axis < 3 ? 1.0 : 0.15);
            expectSame(s.p * tau, s, lo, hi, warm, t, "axis", k++);
            Vector6 tau2 = tau;
            tau2((axis + 1) % 6) = tau(axis);  // two equal components
            expectSame(s.p * tau2, s, lo, hi, warm, t, "axis pair", k++);
            ThrusterVector sym_lo = ThrusterVector::Constant(-40.0);
            ThrusterVector sym_hi = ThrusterVector::Constant(40.0);
            expectSame(s.p * tau2, s, sym_lo, sym_hi, warm, t, "symmetric box", k++);
            if (HasFatalFailure()) {
              return;
            }
          }
        }
      }
      for (int j = 0; j < 300; ++j) {
        // Attainable: a thrust vector with several entries exactly at the limits.
        ThrusterVector inside = ThrusterVector::Zero();
        for (int i = 0; i < 8; ++i) {
          if (!inMask(mask, i)) {
            continue;
          }
          const double r = u(rng);
          inside(i) = r > 0.5 ? hi(i) : (r < -0.5 ? lo(i) : 30.0 * u(rng));
        }
        const Vector6 tau = s.b * inside;
        expectSame(s.p * tau, s, lo, hi, warm, t, "attainable", j);
        expectSame(s.p * (1.5 * tau), s, lo, hi, warm, t, "just beyond", j);
        if (HasFatalFailure()) {
          return;
        }
      }
    }
  }
  report("structured", t);
  EXPECT_GT(t.cases, 3000);
  EXPECT_GE(t.certified, t.cases * 95 / 100);
}

TEST(DirectionPreservingScalingEquivalence, SlowlyVaryingWrenchWithWarmStart) {
  // As the allocator calls it: one call per tick, the wrench turning slowly, rate windows following the
  // previous answer, the warm start carried along.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Tally t;
  const ThrusterLayout layouts[2] = {test::blueRov2Heavy(), test::quadraticHeavy()};
  for (int run = 0; run < 8; ++run) {
    const ThrusterLayout& l = layouts[run % 2];
    const Problem s = problem(l, ThrusterVector::Ones(), firstThrustersMask(8));
    ScalingWarmStart warm;
    Vector6 a = randomWrench(rng, 4.0);
    Vector6 b = randomWrench(rng, 4.0);
    ThrusterVector prev = ThrusterVector::Zero();
    const double step = run < 4 ? 1e9 : 3.0;  // no window / 3 N per tick
    for (int k = 0; k < 1500; ++k) {
      const double ph = 0.004 * k;
      const Vector6 tau = std::cos(ph) * a + std::sin(ph) * b;
      ThrusterVector lo = ThrusterVector::Constant(-test::kT200ReverseN);
      ThrusterVector hi = ThrusterVector::Constant(test::kT200ForwardN);
      lo = lo.cwiseMax(prev - ThrusterVector::Constant(step));
      hi = hi.cwiseMin(prev + ThrusterVector::Constant(step));
      ThrusterVector f_ref;
      ASSERT_EQ(test::referenceMaxDirectionPreservingScale(s.p * tau, s.n, s.nullity, s.mask, lo, hi, f_ref),
                true);
      expectSame(s.p * tau, s, lo, hi, warm, t, "sequence", k);
      if (HasFatalFailure()) {
        return;
      }
      prev = f_ref;
    }
  }
  report("sequence", t);
  EXPECT_GE(t.certified, t.cases * 99 / 100);
}

TEST(DirectionPreservingScalingEquivalence, BoxesAtTheEdgeOfFeasibility) {
  // Boxes around a point α0·f_u + N z0 of the LP's subspace, some thrusters' windows moved off it by
  // 1e-13 … 1e-6 N: feasible, infeasible and feasible only within the enumeration's 1e-9 slack — the cases
  // where a wrong infeasibility proof or feasibility tolerance would show.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Tally t;
  const ThrusterLayout layouts[3] = {test::blueRov2Heavy(), test::quadraticHeavy(), test::sixThrusterCube()};
  for (int li = 0; li < 3; ++li) {
    const ThrusterLayout& l = layouts[li];
    const Problem s = problem(l, ThrusterVector::Ones(), firstThrustersMask(l.count));
    ScalingWarmStart warm;
    for (int k = 0; k < 3000; ++k) {
      const Vector6 tau = randomWrench(rng, 1.0 + 5.0 * u(rng));
      const ThrusterVector f_u = s.p * tau;
      ThrusterVector f0 = u(rng) * f_u;
      for (int j = 0; j < s.nullity; ++j) {
        f0 += 20.0 * (u(rng) - 0.5) * s.n.col(j);
      }
      ThrusterVector lo = ThrusterVector::Zero();
      ThrusterVector hi = ThrusterVector::Zero();
      for (int i = 0; i < l.count; ++i) {
        const double w = u(rng) < 0.5 ? 0.0 : 3.0 * u(rng);  // pinned or a window
        const double shift =
            u(rng) < 0.4 ? (u(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -13.0 + 7.0 * u(rng)) : 0.0;
        lo(i) = f0(i) - w + shift;
        hi(i) = f0(i) + w + shift;
        if (w > 0.0 && u(rng) < 0.5) {
          (u(rng) < 0.5 ? lo(i) : hi(i)) = f0(i) + shift;  // the point on one bound
        }
      }
      expectSame(f_u, s, lo, hi, warm, t, "edge", k);
      if (HasFatalFailure()) {
        return;
      }
    }
  }
  report("edge", t);
  EXPECT_GT(t.feasible, t.cases / 10);
  EXPECT_LT(t.feasible, t.cases * 9 / 10);
}

}  // namespace
}  // namespace auv::core
