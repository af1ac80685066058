// ControlAllocatorTest.cpp — acceptance tests of the allocator as a whole (docs/allocation.md §3): exact
// wrench when feasible, limits never exceeded under saturation, direction no worse than clipping (strictly
// better where clipping distorts), run-time thruster removal, rank-deficient layouts, rate limits, bad input.
// Each solver it chooses between has its own test beside this one (WeightedPseudoInverseTest,
// RedistributionTest, DirectionPreservingScalingTest, SpdSolveTest).
#include "core/allocation/ControlAllocator.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "AllocationTestLayouts.hpp"
#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/WrenchDirection.hpp"

namespace auv::core {
namespace {

constexpr double kLimitSlackN = 1e-12;  //!< round-off allowed on a limit [N]

double maxAbs(const Vector6& v) {
  return v.cwiseAbs().maxCoeff();
}

/// Counts of AllocationMethod values, printed with the test figures.
struct MethodCounts {
  std::array<int, 6> n{};
  void add(AllocationMethod m) { ++n[static_cast<std::size_t>(m)]; }
  void print(std::ostream& os) const {
    os << " [unconstrained " << n[1] << ", redistributed " << n[2] << ", scaled " << n[3] << ", rpi-best "
       << n[4] << ", clipped " << n[5] << "]";
  }
};

/// Plain clipping of the unconstrained solution into the current box: the baseline to beat.
double clippingError(const ControlAllocator& a, const Vector6& tau, const ThrusterVector& lo,
                     const ThrusterVector& hi) {
  const ThrusterVector clip = a.unconstrainedThrust(tau).cwiseMax(lo).cwiseMin(hi);
  return wrenchDirectionErrorRad(tau, a.effectiveness() * clip, a.characteristicLength());
}

void expectWithinLimits(const ThrusterLayout& l, const AllocationResult& r, const ThrusterVector& lo,
                        const ThrusterVector& hi) {
  for (int i = 0; i < l.count; ++i) {
    const ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    ASSERT_GE(r.thrust_n(i), lo(i) - kLimitSlackN) << i;
    ASSERT_LE(r.thrust_n(i), hi(i) + kLimitSlackN) << i;
    ASSERT_GE(r.thrust_n(i), minThrust(t) - kLimitSlackN) << i;
    ASSERT_LE(r.thrust_n(i), maxThrust(t) + kLimitSlackN) << i;
    ASSERT_LE(std::abs(r.command(i)), 1.0) << i;
    // The command reproduces the thrust through the same curve the simulator uses.
    ASSERT_NEAR(commandToThrust(t, r.command(i)), r.thrust_n(i), 1e-9) << i;
  }
}

ThrusterVector randomInBox(std::mt19937_64& rng, const ThrusterVector& lo, const ThrusterVector& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ThrusterVector f;
  for (int i = 0; i < kMaxThrusters; ++i) {
    f(i) = lo(i) + u(rng) * (hi(i) - lo(i));
  }
  return f;
}

struct LayoutCase {
  const char* name;
  ThrusterLayout layout;
  double rate_n_per_s;
};

void PrintTo(const LayoutCase& c, std::ostream* os) {
  *os << c.name;
}

std::vector<LayoutCase> layouts() {
  return {{"BlueRov2HeavyT200", test::blueRov2Heavy(), 0.0},
          {"QuadraticHeavy", test::quadraticHeavy(), 0.0},
          {"QuadraticHeavyRateLimited", test::quadraticHeavy(), 300.0},
          {"SixThrusters", test::sixThrusterCube(), 0.0}};
}

class AllocatorLayouts : public ::testing::TestWithParam<LayoutCase> {
 protected:
  void SetUp() override {
    layout_ = GetParam().layout;
    for (int i = 0; i < layout_.count; ++i) {
      layout_.thrusters[static_cast<std::size_t>(i)].rate_limit_n_per_s = GetParam().rate_n_per_s;
    }
    params_.dt_s = 0.01;
    ASSERT_TRUE(alloc_.init(layout_, params_));
  }
  ThrusterLayout layout_;
  AllocationParams params_;
  ControlAllocator alloc_;
};

// Any τ = B·f with f inside the limits is met to round-off (saturated or not).
TEST_P(AllocatorLayouts, FeasibleWrenchIsMetExactly) {
  // With rate limits the box is the current window (it moves with the history), τ drawn inside it.
  std::mt19937_64 rng(12345);
  int saturated = 0;
  double worst = 0.0;
  MethodCounts methods;
  constexpr int kCases = 3000;
  for (int k = 0; k < kCases; ++k) {
    ThrusterVector lo;
    ThrusterVector hi;
    alloc_.thrustBounds(lo, hi);
    const Vector6 tau = alloc_.effectiveness() * randomInBox(rng, lo, hi);
    const AllocationResult r = alloc_.allocate(tau);
    expectWithinLimits(layout_, r, lo, hi);
    const double err = maxAbs(r.achieved - tau) / (1.0 + maxAbs(tau));
    worst = std::max(worst, err);
    ASSERT_LT(err, 1e-9) << "case " << k;
    ASSERT_EQ(r.faults & kFaultAllocationInfeasible, 0U) << k;
    ASSERT_LT(r.direction_error_rad, 1e-8);
    saturated += r.saturated ? 1 : 0;
    methods.add(r.method);
  }
  std::cout << GetParam().name << ": " << saturated << "/" << kCases
            << " feasible cases needed redistribution; worst relative wrench error " << worst;
  methods.print(std::cout);
  std::cout << "\n";
}

// Large random wrenches: limits are never exceeded and the direction error is never worse than clipping.
TEST_P(AllocatorLayouts, SaturationRespectsLimitsAndNeverLosesToClipping) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> force(-400.0, 400.0);  // [N], well beyond ~180 N attainable
  std::uniform_real_distribution<double> moment(-40.0, 40.0);   // [N m]
  int better = 0;
  int saturated = 0;
  double mean_ours = 0.0;
  double mean_clip = 0.0;
  MethodCounts methods;
  constexpr int kCases = 3000;
  for (int k = 0; k < kCases; ++k) {
    Vector6 tau;
    tau << force(rng), force(rng), force(rng), moment(rng), moment(rng), moment(rng);
    if (k % 3 == 1) {
      tau *= 0.05;  // mix in mildly saturated cases
    }
    ThrusterVector lo;
    ThrusterVector hi;
    alloc_.thrustBounds(lo, hi);
    const double clip = clippingError(alloc_, tau, lo, hi);
    const AllocationResult r = alloc_.allocate(tau);
    expectWithinLimits(layout_, r, lo, hi);
    ASSERT_LE(r.direction_error_rad, clip + 1e-9) << "case " << k;
    ASSERT_NEAR(r.direction_error_rad,
                wrenchDirectionErrorRad(tau, r.achieved, alloc_.characteristicLength()), 1e-12);
    ASSERT_LT(maxAbs(r.achieved - alloc_.effectiveness() * r.thrust_n), 1e-12);
    better += (r.direction_error_rad < clip - 1e-6) ? 1 : 0;
    saturated += r.saturated ? 1 : 0;
    mean_ours += r.direction_error_rad / kCases;
    mean_clip += clip / kCases;
    methods.add(r.method);
  }
  EXPECT_GT(better, kCases / 4);
  std::cout << GetParam().name << ": saturated " << saturated << "/" << kCases << ", strictly better than "
            << "clipping on " << better << ", mean direction error " << mean_ours << " rad vs clipping "
            << mean_clip << " rad";
  methods.print(std::cout);
  std::cout << "\n";
}

INSTANTIATE_TEST_SUITE_P(Layouts, AllocatorLayouts, ::testing::ValuesIn(layouts()),
                         [](const ::testing::TestParamInfo<LayoutCase>& i) { return i.param.name; });

TEST(ControlAllocator, UnsaturatedIsWeightedMinimumNorm) {
  const ThrusterLayout l = test::blueRov2Heavy();
  AllocationParams p;
  p.weights << 1.0, 2.0, 3.0, 4.0, 1.0, 0.5, 2.0, 1.5;
  ControlAllocator a;
  ASSERT_TRUE(a.init(l, p));
  Vector6 tau;
  tau << 10.0, -5.0, 8.0, 0.5, -0.3, 1.0;
  const AllocationResult r = a.allocate(tau);
  EXPECT_FALSE(r.saturated);
  // Independent formula f = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹τ.
  const EffectivenessMatrix& b = a.effectiveness();
  const ThrusterVector w_inv = p.weights.cwiseInverse();
  const Matrix6 g = b * w_inv.asDiagonal() * b.transpose();
  const ThrusterVector f = w_inv.asDiagonal() * b.transpose() * g.inverse() * tau;
  EXPECT_LT((r.thrust_n - f).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(maxAbs(r.achieved - tau), 1e-12);
  EXPECT_EQ(r.faults, kFaultNone);
}

// Pure surge beyond the limits: T1/T2 push forward (51.5 N) but T3/T4 must run in reverse (39.9 N), so
// clipping leaves a pitch moment; the allocator keeps the wrench pure surge.
TEST(ControlAllocator, StrictlyBetterThanClippingWhereClippingDistorts) {
  ControlAllocator a;
  ASSERT_TRUE(a.init(test::blueRov2Heavy(), AllocationParams{}));
  Vector6 tau;
  tau << 500.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  ThrusterVector lo;
  ThrusterVector hi;
  a.thrustBounds(lo, hi);
  const ThrusterVector clip = a.unconstrainedThrust(tau).cwiseMax(lo).cwiseMin(hi);
  const Vector6 clip_w = a.effectiveness() * clip;
  const double clip_err = wrenchDirectionErrorRad(tau, clip_w, a.characteristicLength());
  EXPECT_GT(std::abs(clip_w(kPitch)), 1.0);  // clipping pitches the vehicle [N m]
  EXPECT_GT(clip_err, 0.05);
  const AllocationResult r = a.allocate(tau);
  EXPECT_TRUE(r.saturated);
  EXPECT_NE(r.faults & kFaultAllocationInfeasible, 0U);
  EXPECT_LT(r.direction_error_rad, 1e-9);
  EXPECT_LT(std::abs(r.achieved(kPitch)), 1e-9);
  // It delivers the same surge as clipping, (2·51.5 + 2·39.9)/√2 = 129.26 N, all four horizontals at their
  // limits, and cancels their pitch moment with the vertical thrusters (null space of B).
  EXPECT_NEAR(r.achieved(kX), (2.0 * 51.5 + 2.0 * 39.9) / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.achieved(kX), clip_w(kX), 1e-9);
  EXPECT_GT(r.thrust_n.tail<4>().cwiseAbs().maxCoeff(), 1.0);
  std::cout << "pure surge 500 N: clipping error " << clip_err << " rad (pitch " << clip_w(kPitch)
            << " N m, surge " << clip_w(kX) << " N); allocator error " << r.direction_error_rad
            << " rad, surge " << r.achieved(kX) << " N\n";
}

TEST(ControlAllocator, ThrusterRemovalKeepsFeasibleWrenchAndReenableRestores) {
  ControlAllocator a;
  ASSERT_TRUE(a.init(test::blueRov2Heavy(), AllocationParams{}));
  Vector6 tau;
  tau << 30.0, -15.0, 20.0, 1.5, -1.0, 2.0;
  const AllocationResult original = a.allocate(tau);
  ASSERT_EQ(original.faults, kFaultNone);
  for (int failed = 0; failed < 8; ++failed) {
    a.setThrusterEnabled(failed, false);
    EXPECT_FALSE(a.thrusterEnabled(failed));
    EXPECT_EQ(a.activeCount(), 7);
    EXPECT_EQ(a.activeRank(), 6);
    const AllocationResult r = a.allocate(tau);
    EXPECT_LT(maxAbs(r.achieved - tau), 1e-9) << failed;
    EXPECT_EQ(r.faults, kFaultNone) << failed;
    EXPECT_EQ(r.thrust_n(failed), 0.0);
    EXPECT_EQ(r.command(failed), 0.0);
    a.setThrusterEnabled(failed, true);
    const AllocationResult back = a.allocate(tau);
    EXPECT_LT((back.thrust_n - original.thrust_n).cwiseAbs().maxCoeff(), 1e-12) << failed;
    EXPECT_LT((back.command - original.command).cwiseAbs().maxCoeff(), 1e-12) << failed;
  }
  EXPECT_EQ(a.activeCount(), 8);
  a.setThrusterEnabled(8, false);  // out of range: ignored
  a.setThrusterEnabled(-1, false);
  EXPECT_EQ(a.activeCount(), 8);
}

TEST(ControlAllocator, ADisabledSetEqualsDisablingEachOne) {
  ControlAllocator by_mask;
  ControlAllocator one_by_one;
  ASSERT_TRUE(by_mask.init(test::blueRov2Heavy(), AllocationParams{}));
  ASSERT_TRUE(one_by_one.init(test::blueRov2Heavy(), AllocationParams{}));
  Vector6 tau;
  tau << 30.0, -15.0, 20.0, 1.5, -1.0, 2.0;
  by_mask.setDisabledThrusters(0x21U | 0x100U);  // thrusters 0 and 5; bit 8 is beyond the layout: ignored
  one_by_one.setThrusterEnabled(0, false);
  one_by_one.setThrusterEnabled(5, false);
  EXPECT_EQ(by_mask.activeCount(), 6);
  EXPECT_FALSE(by_mask.thrusterEnabled(0));
  EXPECT_FALSE(by_mask.thrusterEnabled(5));
  const AllocationResult a = by_mask.allocate(tau);
  const AllocationResult b = one_by_one.allocate(tau);
  EXPECT_EQ(a.thrust_n, b.thrust_n);
  EXPECT_EQ(a.command, b.command);
  EXPECT_EQ(a.thrust_n(0), 0.0);
  by_mask.setDisabledThrusters(0U);
  EXPECT_EQ(by_mask.activeCount(), 8) << "a cleared set brings every thruster back";
}

TEST(ControlAllocator, LosingRankFlagsInfeasibleAndStaysWithinLimits) {
  ControlAllocator a;
  ASSERT_TRUE(a.init(test::blueRov2Heavy(), AllocationParams{}));
  a.setThrusterEnabled(0, false);  // both front horizontals gone: X, Y, N from T3/T4 only (rank 5)
  a.setThrusterEnabled(1, false);
  EXPECT_EQ(a.activeRank(), 5);
  Vector6 tau;
  tau << 20.0, 0.0, 0.0, 0.0, 0.0, 3.0;
  ThrusterVector lo;
  ThrusterVector hi;
  a.thrustBounds(lo, hi);
  const AllocationResult r = a.allocate(tau);
  expectWithinLimits(test::blueRov2Heavy(), r, lo, hi);
  EXPECT_NE(r.faults & kFaultAllocationInfeasible, 0U);
  EXPECT_EQ(r.thrust_n(0), 0.0);
  EXPECT_EQ(r.thrust_n(1), 0.0);
  // Everything off: no thrust, flagged.
  for (int i = 2; i < 8; ++i) {
    a.setThrusterEnabled(i, false);
  }
  const AllocationResult none = a.allocate(tau);
  EXPECT_NE(none.faults & kFaultNoThrusters, 0U);
  EXPECT_EQ(none.thrust_n.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ControlAllocator, RankDeficientLayoutRejected) {
  ControlAllocator a;
  ThrusterLayout l = test::blueRov2Heavy();
  for (int i = 0; i < 8; ++i) {
    l.thrusters[static_cast<std::size_t>(i)].direction = Vector3::UnitX();  // all push along x
  }
  EXPECT_FALSE(a.init(l, AllocationParams{}));
  EXPECT_FALSE(a.initialised());
  l = test::blueRov2Heavy();
  l.count = 5;  // five columns can never span six DOF
  EXPECT_FALSE(a.init(l, AllocationParams{}));
  l = test::blueRov2Heavy();
  l.thrusters[7] = l.thrusters[4];  // T8 duplicates T5: verticals lose roll/pitch independence? rank 6 still?
  l.thrusters[6] = l.thrusters[4];
  l.thrusters[5] = l.thrusters[4];  // all verticals at one point: Z, K, M collapse to rank 1 → 4 total
  EXPECT_FALSE(a.init(l, AllocationParams{}));
  // Uninitialised allocator refuses to produce thrust.
  const AllocationResult r = a.allocate(Vector6::Ones());
  EXPECT_NE(r.faults & kFaultNoThrusters, 0U);
  EXPECT_EQ(r.thrust_n.cwiseAbs().maxCoeff(), 0.0);
  // Bad parameters.
  AllocationParams p;
  p.weights(3) = 0.0;
  EXPECT_FALSE(a.init(test::blueRov2Heavy(), p));
  p = AllocationParams{};
  p.dt_s = 0.0;
  EXPECT_FALSE(a.init(test::blueRov2Heavy(), p));
  EXPECT_TRUE(a.init(test::blueRov2Heavy(), AllocationParams{}));
}

// A step in τ is spread over ticks at ≤ rate·dt per tick, along the requested direction, then met exactly.
TEST(ControlAllocator, RateLimitSpreadsAStep) {
  ThrusterLayout l = test::quadraticHeavy();
  for (int i = 0; i < 8; ++i) {
    l.thrusters[static_cast<std::size_t>(i)].rate_limit_n_per_s = 50.0;  // [N/s]
  }
  AllocationParams p;
  p.dt_s = 0.01;  // → 0.5 N per tick
  ControlAllocator a;
  ASSERT_TRUE(a.init(l, p));
  Vector6 tau;
  tau << 40.0, 10.0, -30.0, 1.0, 0.5, -2.0;
  const double step_n = 50.0 * 0.01;
  const ThrusterVector f_min_norm = a.unconstrainedThrust(tau);
  // After t ticks every thrust is within ±t·step, so |τ_j| ≤ t·step·Σ_i|B_ji|: a lower bound on the ticks.
  double min_ticks = 0.0;
  for (int j = 0; j < kDof; ++j) {
    min_ticks = std::max(min_ticks, std::abs(tau(j)) / (step_n * a.effectiveness().row(j).cwiseAbs().sum()));
  }
  ThrusterVector prev = ThrusterVector::Zero();
  int ticks = 0;
  bool met = false;
  for (; ticks < 1000 && !met; ++ticks) {
    ThrusterVector lo;
    ThrusterVector hi;
    a.thrustBounds(lo, hi);
    const AllocationResult r = a.allocate(tau);
    expectWithinLimits(l, r, lo, hi);
    ASSERT_LE((r.thrust_n - prev).cwiseAbs().maxCoeff(), step_n + kLimitSlackN) << ticks;
    ASSERT_LT(r.direction_error_rad, 1e-9) << ticks;  // ramps along τ
    prev = r.thrust_n;
    met = maxAbs(r.achieved - tau) < 1e-9;
    if (!met) {
      ASSERT_TRUE(r.saturated);
      ASSERT_NE(r.faults & kFaultAllocationInfeasible, 0U);
    }
  }
  ASSERT_TRUE(met);
  EXPECT_GE(ticks, static_cast<int>(std::ceil(min_ticks)));
  // Once met it stays met and drifts (within the rate window) to the weighted minimum-norm solution.
  for (int k = 0; k < 200; ++k) {
    const AllocationResult r = a.allocate(tau);
    ASSERT_LT(maxAbs(r.achieved - tau), 1e-9) << k;
    ASSERT_LE((r.thrust_n - prev).cwiseAbs().maxCoeff(), step_n + kLimitSlackN) << k;
    prev = r.thrust_n;
  }
  EXPECT_LT((prev - f_min_norm).cwiseAbs().maxCoeff(), 1e-12);
  std::cout << "rate limit 0.5 N/tick: step met after " << ticks << " ticks (lower bound " << min_ticks
            << ", min-norm largest thrust " << f_min_norm.cwiseAbs().maxCoeff() << " N)\n";
  // reset() forgets the history: the next tick starts from zero thrust again.
  a.reset();
  const AllocationResult first = a.allocate(tau);
  EXPECT_LE(first.thrust_n.cwiseAbs().maxCoeff(), step_n + kLimitSlackN);
  // Removing the request ramps down at the same rate.
  const AllocationResult down = a.allocate(Vector6::Zero());
  EXPECT_LE((down.thrust_n - first.thrust_n).cwiseAbs().maxCoeff(), step_n + kLimitSlackN);
}

TEST(ControlAllocator, NonFiniteWrenchIsAFault) {
  ControlAllocator a;
  ASSERT_TRUE(a.init(test::blueRov2Heavy(), AllocationParams{}));
  Vector6 tau = Vector6::Zero();
  tau(kYaw) = std::numeric_limits<double>::quiet_NaN();
  const AllocationResult r = a.allocate(tau);
  EXPECT_NE(r.faults & kFaultNonFiniteInput, 0U);
  EXPECT_TRUE(r.thrust_n.allFinite());
  EXPECT_TRUE(r.command.allFinite());
  EXPECT_EQ(r.thrust_n.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ControlAllocator, ReversedThrustersCommandTheOtherWay) {
  ControlAllocator a;
  const ThrusterLayout l = test::quadraticHeavy();  // T6, T7 direction_sign = −1
  ASSERT_TRUE(a.init(l, AllocationParams{}));
  Vector6 tau = Vector6::Zero();
  tau(kZ) = -40.0;  // up: all verticals push along their direction (0, 0, −1)
  const AllocationResult r = a.allocate(tau);
  ASSERT_LT(maxAbs(r.achieved - tau), 1e-9);
  for (int i = 4; i < 8; ++i) {
    EXPECT_GT(r.thrust_n(i), 0.0) << i;
    const double sign = l.thrusters[static_cast<std::size_t>(i)].direction_sign;
    EXPECT_GT(r.command(i) * sign, 0.0) << i;
  }
}

}  // namespace
}  // namespace auv::core
