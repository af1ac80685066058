// ReferenceGeneratorTest.cpp — the desired trajectory ηd, η̇d, η̈d (docs/reference-trajectory.md): mutual
// consistency by finite differences (O(dt²)), continuity across square-wave edges, steady state, agreement
// with fine-step RK4 of the continuous filter, hold / waypoints / holdAt, determinism, per-DOF independence,
// and the peak rates documented for paperSquareWaveDefaults().
#include "core/reference/ReferenceGenerator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "FilterTestSupport.hpp"

namespace auv::core {
namespace {

// Peaks of the unit-step response of ω³/(s+ω)³ (analytic): ẏ at ωt = 2, ÿ at ωt = 2 − √2, ⃛y at t = 0⁺.
const Scalar kPeakRatePerOmega = 2.0 * std::exp(-2.0);                                          // 0.2707
const Scalar kPeakAccelPerOmega2 = std::exp(-(2.0 - std::sqrt(2.0))) * (std::sqrt(2.0) - 1.0);  // 0.2306

struct Recording {
  std::vector<ReferenceSample> samples;
  std::vector<Vector6> inputs;  // input held over [t_k, t_k + dt)
};

Recording run(const ReferenceParams& params, const Vector6& initial_eta, int steps) {
  ReferenceGenerator gen;
  gen.init(params, initial_eta);
  Recording r;
  r.samples.reserve(static_cast<std::size_t>(steps));
  r.inputs.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    r.inputs.push_back(gen.input());
    r.samples.push_back(gen.step());
  }
  return r;
}

std::size_t idx(int k) {
  return static_cast<std::size_t>(k);
}

/// k is an edge sample when the input held from t_k differs from the one held before it.
bool isEdge(const Recording& r, int k, int dof) {
  return k > 0 && r.inputs[idx(k)](dof) != r.inputs[idx(k - 1)](dof);
}

ReferenceParams paper() {
  return paperSquareWaveDefaults();
}

constexpr int kPaperSteps = 200000;  // 200 s at 1 kHz: several edges of every DOF (shortest half period 20 s)

TEST(ReferenceGeneratorTest, FirstSampleIsInitialPoseAtRestAndTimeAdvancesByDt) {
  ReferenceGenerator gen;
  const Vector6 eta0 = Vector6::LinSpaced(-0.5, 0.5);
  gen.init(paper(), eta0);
  EXPECT_EQ(gen.timeS(), 0.0);
  const ReferenceSample s0 = gen.step();
  EXPECT_EQ(s0.eta_d, eta0);
  EXPECT_EQ(s0.eta_d_dot, Vector6::Zero());
  EXPECT_EQ(s0.eta_d_ddot, Vector6::Zero());
  EXPECT_EQ(gen.timeS(), 0.001);
  for (int k = 1; k < 1000; ++k) {
    (void)gen.step();
  }
  EXPECT_EQ(gen.tick(), 1000U);
  EXPECT_DOUBLE_EQ(gen.timeS(), 1.0);
}

TEST(ReferenceGeneratorTest, PositionRateAccelerationAreMutuallyConsistent) {
  // Central differences of exact samples: (η_{k+1} − η_{k−1})/2dt − η̇_k = dt²/6·η⃛(ξ), everywhere
  // (η is C²). For η̇ vs η̈ the same O(dt²) bound with η⁗ holds away from edges; on an edge sample η⃛
  // jumps by J = ω³Δu and the error is J·dt/4 = O(dt) — still no step.
  const ReferenceParams p = paper();
  const Scalar dt = p.dt_s;
  const Recording r = run(p, Vector6::Zero(), kPaperSteps);
  int edges = 0;
  for (int i = 0; i < kDof; ++i) {
    const Scalar w = p.filter.bandwidth_rad_s(i);
    const Scalar du_max = 2.0 * p.square.amplitude(i);
    const Scalar round = 1e-12;                                                // rounding of the quotient
    const Scalar tol_rate = dt * dt / 6.0 * 1.2 * w * w * w * du_max + round;  // |η⃛| ≤ ω³Δu
    const Scalar tol_accel_smooth =
        dt * dt / 6.0 * 1.2 * 3.0 * w * w * w * w * du_max + round;  // |η⁗| ≤ 3ω⁴Δu
    const Scalar tol_accel_edge = dt / 4.0 * 1.2 * w * w * w * du_max + tol_accel_smooth;
    Scalar worst_rate = 0.0;
    Scalar worst_accel = 0.0;
    for (int k = 1; k + 1 < kPaperSteps; ++k) {
      const ReferenceSample& a = r.samples[idx(k - 1)];
      const ReferenceSample& b = r.samples[idx(k)];
      const ReferenceSample& c = r.samples[idx(k + 1)];
      const Scalar rate_err = std::abs((c.eta_d(i) - a.eta_d(i)) / (2.0 * dt) - b.eta_d_dot(i));
      const Scalar accel_err = std::abs((c.eta_d_dot(i) - a.eta_d_dot(i)) / (2.0 * dt) - b.eta_d_ddot(i));
      worst_rate = std::max(worst_rate, rate_err);
      worst_accel = std::max(worst_accel, accel_err);
      ASSERT_LE(rate_err, tol_rate) << "dof " << i << " k " << k;
      if (isEdge(r, k, i)) {
        ++edges;
        ASSERT_LE(accel_err, tol_accel_edge) << "dof " << i << " edge k " << k;
      } else {
        ASSERT_LE(accel_err, tol_accel_smooth) << "dof " << i << " k " << k;
      }
    }
    EXPECT_GT(worst_rate, 0.0);
    EXPECT_GT(worst_accel, 0.0);
  }
  EXPECT_GE(edges, 6 * 4);  // the check really covered edges of every DOF
}

TEST(ReferenceGeneratorTest, FiniteDifferenceErrorShrinksAsDtSquared) {
  // The same continuous signal sampled at dt and dt/2: the central-difference error ratio is ≈ 4.
  ReferenceParams p = paper();
  auto worst = [&](Scalar dt) {
    p.dt_s = dt;
    const int steps = static_cast<int>(std::lround(100.0 / dt));
    const Recording r = run(p, Vector6::Zero(), steps);
    Scalar e = 0.0;
    for (int k = 1; k + 1 < steps; ++k) {
      e = std::max(e,
                   std::abs((r.samples[idx(k + 1)].eta_d(kX) - r.samples[idx(k - 1)].eta_d(kX)) / (2.0 * dt) -
                            r.samples[idx(k)].eta_d_dot(kX)));
    }
    return e;
  };
  const Scalar ratio = worst(0.02) / worst(0.01);
  EXPECT_GT(ratio, 3.6);
  EXPECT_LT(ratio, 4.4);
}

TEST(ReferenceGeneratorTest, SignalsAreContinuousAcrossEdgesWhileTheInputSteps) {
  const ReferenceParams p = paper();
  const Scalar dt = p.dt_s;
  const Recording r = run(p, Vector6::Zero(), kPaperSteps);
  int edges = 0;
  for (int i = 0; i < kDof; ++i) {
    const Scalar w = p.filter.bandwidth_rad_s(i);
    const Scalar du = 2.0 * p.square.amplitude(i);
    for (int k = 1; k + 1 < kPaperSteps; ++k) {
      if (!isEdge(r, k, i)) {
        continue;
      }
      ++edges;
      const ReferenceSample& before = r.samples[idx(k)];  // x_k: last sample before the new input acts
      const ReferenceSample& after = r.samples[idx(k + 1)];
      const Scalar input_jump = std::abs(r.inputs[idx(k)](i) - r.inputs[idx(k - 1)](i));
      EXPECT_NEAR(input_jump, du, 1e-12);  // the square wave itself steps by 2·amplitude
      EXPECT_LE(std::abs(after.eta_d(i) - before.eta_d(i)), 1.05 * kPeakRatePerOmega * w * du * dt);
      EXPECT_LE(std::abs(after.eta_d_dot(i) - before.eta_d_dot(i)),
                1.05 * kPeakAccelPerOmega2 * w * w * du * dt);
      EXPECT_LE(std::abs(after.eta_d_ddot(i) - before.eta_d_ddot(i)), 1.05 * w * w * w * du * dt);
      // η⃛ is what jumps: the change of slope of η̈ across the edge is ω³·Δu.
      const Scalar jerk_after = (after.eta_d_ddot(i) - before.eta_d_ddot(i)) / dt;
      const Scalar jerk_before = (before.eta_d_ddot(i) - r.samples[idx(k - 1)].eta_d_ddot(i)) / dt;
      const Scalar du_signed = r.inputs[idx(k)](i) - r.inputs[idx(k - 1)](i);
      EXPECT_NEAR(jerk_after - jerk_before, w * w * w * du_signed, 0.01 * w * w * w * du);
    }
  }
  EXPECT_GE(edges, 6 * 4);
}

TEST(ReferenceGeneratorTest, SettlesToTheSquareWaveLevel) {
  // Long periods (half period 200 s = 100/ω): just before each edge the filter has settled.
  ReferenceParams p = paper();
  p.square.period_s = Vector6::Constant(400.0);
  p.square.offset << 1.0, -2.0, 15.0, 0.1, -0.1, 3.0;
  const Recording r = run(p, Vector6::Zero(), 820000);  // two full periods and a bit
  int checked = 0;
  for (int k = 1; k < 820000; ++k) {
    for (int i = 0; i < kDof; ++i) {
      if (!isEdge(r, k, i)) {
        continue;
      }
      const ReferenceSample& s = r.samples[idx(k)];
      const Scalar level = r.inputs[idx(k - 1)](i);
      EXPECT_NEAR(s.eta_d(i), level, 1e-9 * std::abs(level)) << "dof " << i << " k " << k;
      EXPECT_NEAR(s.eta_d_dot(i), 0.0, 1e-12);
      EXPECT_NEAR(s.eta_d_ddot(i), 0.0, 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6 * 4);  // edges at 200, 400, 600, 800 s
}

TEST(ReferenceGeneratorTest, AgreesWithFineStepRk4OfTheContinuousFilter) {
  const ReferenceParams p = paper();
  constexpr int kSteps = 130000;  // 130 s: edges of every DOF
  const Recording r = run(p, Vector6::Zero(), kSteps);
  std::array<Vector3, kDof> x{};
  for (Vector3& xi : x) {
    xi.setZero();
  }
  Vector6 worst = Vector6::Zero();
  for (int k = 0; k < kSteps; ++k) {
    const ReferenceSample& s = r.samples[idx(k)];
    for (int i = 0; i < kDof; ++i) {
      const Vector3 gen(s.eta_d(i), s.eta_d_dot(i), s.eta_d_ddot(i));
      worst(i) = std::max(worst(i), (gen - x[static_cast<std::size_t>(i)]).cwiseAbs().maxCoeff());
      x[static_cast<std::size_t>(i)] = test::rk4Interval(x[static_cast<std::size_t>(i)], r.inputs[idx(k)](i),
                                                         p.filter.bandwidth_rad_s(i), p.dt_s, 4);
    }
  }
  for (int i = 0; i < kDof; ++i) {
    EXPECT_LT(worst(i), 1e-11 * p.square.amplitude(i)) << "dof " << i;
  }
}

TEST(ReferenceGeneratorTest, PaperDefaultsHaveTheDocumentedPeaks) {
  // Peaks over 300 s equal the analytic peaks of a full edge Δu = 2·amplitude (ReferenceParams.hpp table)
  // to 1 %: consecutive edges barely overlap (residual < 0.3 %).
  const ReferenceParams p = paper();
  const Recording r = run(p, Vector6::Zero(), 300000);
  Vector6 peak_rate = Vector6::Zero();
  Vector6 peak_accel = Vector6::Zero();
  for (const ReferenceSample& s : r.samples) {
    peak_rate = peak_rate.cwiseMax(s.eta_d_dot.cwiseAbs());
    peak_accel = peak_accel.cwiseMax(s.eta_d_ddot.cwiseAbs());
  }
  for (int i = 0; i < kDof; ++i) {
    const Scalar w = p.filter.bandwidth_rad_s(i);
    const Scalar du = 2.0 * p.square.amplitude(i);
    EXPECT_NEAR(peak_rate(i), kPeakRatePerOmega * w * du, 0.01 * kPeakRatePerOmega * w * du) << "dof " << i;
    EXPECT_NEAR(peak_accel(i), kPeakAccelPerOmega2 * w * w * du, 0.01 * kPeakAccelPerOmega2 * w * w * du)
        << "dof " << i;
  }
  EXPECT_NEAR(peak_rate(kX), 0.54, 0.01);     // [m/s]
  EXPECT_NEAR(peak_accel(kX), 0.23, 0.005);   // [m/s²]
  EXPECT_NEAR(peak_accel(kZ), 0.115, 0.003);  // [m/s²]
}

ReferenceParams waypointParams(bool loop) {
  ReferenceParams p;
  p.mode = ReferenceMode::kWaypoints;
  p.filter.bandwidth_rad_s = Vector6::Constant(1.0);  // dwell 30 s = 30/ω: residual 4.5e-11 of a step
  p.waypoints.count = 3;
  p.waypoints.loop = loop;
  p.waypoints.points[0] = {(Vector6() << 5.0, 0.0, 2.0, 0.0, 0.0, 0.5).finished(), 30.0};
  p.waypoints.points[1] = {(Vector6() << 5.0, 5.0, 2.0, 0.1, 0.0, 1.5).finished(), 30.0};
  p.waypoints.points[2] = {(Vector6() << -3.0, 1.0, 4.0, 0.0, -0.1, -2.5).finished(), 30.0};
  return p;
}

TEST(ReferenceGeneratorTest, WaypointsAreReachedInOrderWithTheirDwellAndTheLastIsHeld) {
  const ReferenceParams p = waypointParams(false);
  constexpr int kDwellTicks = 30000;
  const Recording r = run(p, Vector6::Zero(), 4 * kDwellTicks);
  for (int w = 0; w < 3; ++w) {
    const Vector6& target = p.waypoints.points[idx(w)].eta;
    // Dwell timing: point w is the input for exactly ticks [w·30000, (w+1)·30000).
    EXPECT_EQ(r.inputs[idx(w * kDwellTicks)], target) << "waypoint " << w;
    EXPECT_EQ(r.inputs[idx((w + 1) * kDwellTicks - 1)], target) << "waypoint " << w;
    if (w > 0) {
      EXPECT_NE(r.inputs[idx(w * kDwellTicks - 1)], target) << "waypoint " << w;
    }
    // Reached by the end of its dwell.
    const ReferenceSample& s = r.samples[idx((w + 1) * kDwellTicks - 1)];
    EXPECT_LT((s.eta_d - target).cwiseAbs().maxCoeff(), 1e-9) << "waypoint " << w;
    EXPECT_LT(s.eta_d_dot.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(s.eta_d_ddot.cwiseAbs().maxCoeff(), 1e-9);
  }
  // After the last point: held.
  for (int k = 3 * kDwellTicks; k < 4 * kDwellTicks; ++k) {
    ASSERT_EQ(r.inputs[idx(k)], p.waypoints.points[2].eta);
  }
  EXPECT_LT((r.samples.back().eta_d - p.waypoints.points[2].eta).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ReferenceGeneratorTest, WaypointLoopStartsAgainAtTheFirstPoint) {
  const ReferenceParams p = waypointParams(true);
  constexpr int kDwellTicks = 30000;
  const Recording r = run(p, Vector6::Zero(), 4 * kDwellTicks);
  EXPECT_EQ(r.inputs[idx(3 * kDwellTicks - 1)], p.waypoints.points[2].eta);
  EXPECT_EQ(r.inputs[idx(3 * kDwellTicks + 1)], p.waypoints.points[0].eta);
  EXPECT_LT((r.samples.back().eta_d - p.waypoints.points[0].eta).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ReferenceGeneratorTest, EmptyWaypointListHoldsTheInitialPose) {
  ReferenceParams p = waypointParams(false);
  p.waypoints.count = 0;
  p.hold_eta = Vector6::Constant(9.0);  // not used in waypoint mode
  const Vector6 eta0 = Vector6::LinSpaced(1.0, 2.0);
  const Recording r = run(p, eta0, 1000);
  EXPECT_EQ(r.inputs.back(), eta0);
  EXPECT_EQ(r.samples.back().eta_d, eta0);
}

TEST(ReferenceGeneratorTest, HoldModeGoesSmoothlyToTheHoldPose) {
  ReferenceParams p;
  p.mode = ReferenceMode::kHold;
  p.hold_eta << 1.0, -2.0, 3.0, 0.1, -0.2, 0.3;
  p.filter.bandwidth_rad_s = Vector6::Constant(0.5);
  const Recording r = run(p, Vector6::Zero(), 80000);  // 40/ω
  EXPECT_LT((r.samples.back().eta_d - p.hold_eta).cwiseAbs().maxCoeff(), 1e-12);
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    // Critically damped from rest: monotone towards the target, never beyond it.
    ASSERT_TRUE(
        ((r.samples[k].eta_d.array() * p.hold_eta.array().sign()) <= p.hold_eta.array().abs() + 1e-15).all());
  }
}

TEST(ReferenceGeneratorTest, HoldAtSwitchesSmoothlyInTheMiddleOfATransition) {
  const ReferenceParams p = paper();
  const Scalar dt = p.dt_s;
  ReferenceGenerator gen;
  gen.init(p, Vector6::Zero());
  for (int k = 0; k < 4000; ++k) {  // 4 s into the first transition: η̇d and η̈d are large
    (void)gen.step();
  }
  const ReferenceSample before = gen.step();
  ASSERT_GT(before.eta_d_dot(kX), 0.1);
  const Vector6 hold = (Vector6() << -1.0, 0.5, 2.0, 0.0, 0.05, -0.1).finished();
  gen.holdAt(hold);
  EXPECT_EQ(gen.params().mode, ReferenceMode::kHold);
  EXPECT_EQ(gen.params().hold_eta, hold);
  EXPECT_EQ(gen.input(), hold);
  const ReferenceSample after = gen.step();
  const ReferenceSample after2 = gen.step();
  for (int i = 0; i < kDof; ++i) {
    const Scalar w = p.filter.bandwidth_rad_s(i);
    EXPECT_LE(std::abs(after.eta_d(i) - before.eta_d(i)), 1.0 * dt);  // |η̇d| < 1 m/s, rad/s
    EXPECT_LE(std::abs(after.eta_d_dot(i) - before.eta_d_dot(i)), 1.0 * dt);
    // η̈ changes by ≤ dt·(|η⃛| before + ω³·|input change|): no step.
    EXPECT_LE(std::abs(after2.eta_d_ddot(i) - after.eta_d_ddot(i)), dt * w * w * w * 10.0);
  }
  for (int k = 0; k < 100000; ++k) {
    (void)gen.step();
  }
  EXPECT_LT((gen.peek().eta_d - hold).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ReferenceGeneratorTest, IsBitIdenticalWhenRunTwice) {
  const Recording a = run(paper(), Vector6::Constant(0.1), 50000);
  const Recording b = run(paper(), Vector6::Constant(0.1), 50000);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  // Bit-identical, not just ==: memcmp also tells −0 from +0 (intentional object-representation compare).
  auto same_bits = [](const Vector6& x, const Vector6& y) {
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
    return std::memcmp(x.data(), y.data(), sizeof(Vector6)) == 0;
  };
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_TRUE(same_bits(a.samples[k].eta_d, b.samples[k].eta_d)) << k;
    ASSERT_TRUE(same_bits(a.samples[k].eta_d_dot, b.samples[k].eta_d_dot)) << k;
    ASSERT_TRUE(same_bits(a.samples[k].eta_d_ddot, b.samples[k].eta_d_ddot)) << k;
  }
}

TEST(ReferenceGeneratorTest, EachDofIsIndependentOfTheOthers) {
  const ReferenceParams a = paper();
  ReferenceParams b = a;
  b.square.amplitude(kPitch) = 0.3;
  b.square.period_s(kPitch) = 17.0;
  b.square.phase_s(kPitch) = 2.0;
  b.filter.bandwidth_rad_s(kPitch) = 2.0;
  const Recording ra = run(a, Vector6::Zero(), 60000);
  const Recording rb = run(b, Vector6::Zero(), 60000);
  bool pitch_differs = false;
  for (std::size_t k = 0; k < ra.samples.size(); ++k) {
    for (int i = 0; i < kDof; ++i) {
      if (i == kPitch) {
        pitch_differs = pitch_differs || ra.samples[k].eta_d(i) != rb.samples[k].eta_d(i);
        continue;
      }
      ASSERT_EQ(ra.samples[k].eta_d(i), rb.samples[k].eta_d(i));
      ASSERT_EQ(ra.samples[k].eta_d_dot(i), rb.samples[k].eta_d_dot(i));
      ASSERT_EQ(ra.samples[k].eta_d_ddot(i), rb.samples[k].eta_d_ddot(i));
    }
  }
  EXPECT_TRUE(pitch_differs);
  // The defaults really differ per DOF (paper §5): distinct periods, and distinct amplitudes per unit.
  for (int i = 0; i < kDof; ++i) {
    for (int j = i + 1; j < kDof; ++j) {
      EXPECT_NE(a.square.period_s(i), a.square.period_s(j)) << i << " " << j;
      if ((i < 3) == (j < 3)) {
        EXPECT_NE(a.square.amplitude(i), a.square.amplitude(j)) << i << " " << j;
      }
    }
  }
}

TEST(ReferenceGeneratorTest, AnglesAreNotWrapped) {
  ReferenceParams p;
  p.mode = ReferenceMode::kHold;
  p.hold_eta(kYaw) = 3.5;  // > π
  p.filter.bandwidth_rad_s = Vector6::Constant(1.0);
  const Recording r = run(p, Vector6::Zero(), 40000);
  EXPECT_NEAR(r.samples.back().eta_d(kYaw), 3.5, 1e-12);
}

TEST(ReferenceGeneratorTest, BadParametersAreClampedAndNeverProduceNan) {
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  ReferenceParams p = paper();
  p.dt_s = 0.0;
  p.filter.bandwidth_rad_s << 0.0, -1.0, nan, 0.5, 0.5, 0.5;
  p.square.period_s << 0.0, -3.0, nan, 40.0, 70.0, 90.0;
  ReferenceGenerator gen;
  gen.init(p, Vector6::Zero());
  EXPECT_EQ(gen.params().dt_s, kMinFilterStep_s);
  EXPECT_EQ(gen.params().filter.bandwidth_rad_s(kX), kMinFilterBandwidth_rad_s);
  EXPECT_EQ(gen.params().square.period_s(kY), kMinSquareWavePeriod_s);
  for (int k = 0; k < 10000; ++k) {
    const ReferenceSample s = gen.step();
    ASSERT_TRUE(s.eta_d.allFinite() && s.eta_d_dot.allFinite() && s.eta_d_ddot.allFinite()) << k;
  }
  EXPECT_GT(gen.timeS(), 0.0);
}

}  // namespace
}  // namespace auv::core
