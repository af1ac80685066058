// ThirdOrderFilterTest.cpp — the exact ZOH discretisation of ω³/(s+ω)³: Φ and Γ against an independent
// matrix exponential, the step response against its closed form, a piecewise-constant input against
// fine-step RK4 of the continuous ODE, steady state, and the clamps that keep bad parameters finite.
#include "core/reference/ThirdOrderFilter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "FilterTestSupport.hpp"

namespace auv::core {
namespace {

struct Case {
  Scalar w_rad_s;
  Scalar dt_s;
};

// h = ω·dt from 2.5e-4 (the default filter at 1 kHz) to 6 (coarse step, where a short series would fail).
constexpr std::array<Case, 7> kCases{
    {{0.25, 0.001}, {0.5, 0.001}, {1.0, 0.01}, {2.0, 0.25}, {0.5, 2.0}, {3.0, 1.5}, {40.0, 0.15}}};

TEST(ThirdOrderFilterTest, PhiAndGammaEqualTheMatrixExponential) {
  // The reference is computed in long double. Where long double is only a double (armhf: 53-bit mantissa),
  // the reference itself carries ~1e4 ulp at ω·dt = 6, so Φ is checked to 1e-11 there instead of 1e-14.
  constexpr bool kExtendedReference =
      std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits;
  constexpr Scalar kPhiTolerance = kExtendedReference ? 1e-14 : 1e-11;
  for (const Case& c : kCases) {
    const test::Matrix4L ref = test::augmentedExponential(c.w_rad_s, c.dt_s);
    const Matrix3 phi = ThirdOrderFilter::transitionMatrix(c.w_rad_s, c.dt_s);
    const Vector3 gamma = ThirdOrderFilter::inputMatrix(c.w_rad_s, c.dt_s);
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) {
        const Scalar expected = static_cast<Scalar>(ref(r, k));
        EXPECT_NEAR(phi(r, k), expected, kPhiTolerance * (1.0 + std::abs(expected)))
            << "w=" << c.w_rad_s << " dt=" << c.dt_s;
      }
      // Γ entry by entry to 1e-12 *relative*: Γ₁ ≈ h³/6 is ~1e-12 at 1 kHz and must keep its digits.
      const Scalar expected = static_cast<Scalar>(ref(r, 3));
      EXPECT_NEAR(gamma(r), expected, 1e-12 * std::abs(expected))
          << "row " << r << " w=" << c.w_rad_s << " dt=" << c.dt_s;
    }
  }
}

TEST(ThirdOrderFilterTest, GammaIsConsistentWithUnitDcGain) {
  // For this A, B: Γ = A⁻¹(Φ − I)B = (I − Φ)e₁, i.e. a constant input is a fixed point at y = u.
  for (const Case& c : kCases) {
    const Matrix3 phi = ThirdOrderFilter::transitionMatrix(c.w_rad_s, c.dt_s);
    const Vector3 gamma = ThirdOrderFilter::inputMatrix(c.w_rad_s, c.dt_s);
    const Vector3 expected = (Matrix3::Identity() - phi).col(0);
    EXPECT_LT((gamma - expected).cwiseAbs().maxCoeff(), 1e-15 * (1.0 + phi.cwiseAbs().maxCoeff()));
  }
}

TEST(ThirdOrderFilterTest, StepResponseIsTheExactlySampledContinuousResponse) {
  for (const Case& c : {Case{0.5, 0.001}, Case{2.0, 0.05}, Case{0.2, 0.5}}) {
    ThirdOrderFilter f;
    f.init(c.w_rad_s, c.dt_s, 0.0);
    const int steps = static_cast<int>(std::lround(60.0 / (c.w_rad_s * c.dt_s)));  // 60/ω
    Scalar worst = 0.0;
    for (int k = 0; k <= steps; ++k) {
      const Vector3 exact = test::unitStepResponse(c.w_rad_s, static_cast<Scalar>(k) * c.dt_s);
      const Vector3 scale(1.0, c.w_rad_s, c.w_rad_s * c.w_rad_s);  // natural size of y, ẏ, ÿ
      worst = std::max(worst, ((f.state() - exact).cwiseQuotient(scale)).cwiseAbs().maxCoeff());
      f.step(1.0);
    }
    EXPECT_LT(worst, 1e-11) << "w=" << c.w_rad_s << " dt=" << c.dt_s;
  }
}

TEST(ThirdOrderFilterTest, AgreesWithFineStepRk4OfTheOdeForAHeldInput) {
  // A deterministic piecewise-constant input with steps of several sizes and signs, as a ZOH sees it.
  for (const Case& c : {Case{0.5, 0.001}, Case{2.0, 0.01}, Case{8.0, 0.05}}) {
    ThirdOrderFilter f;
    f.init(c.w_rad_s, c.dt_s, 0.3);
    Vector3 rk = Vector3(0.3, 0.0, 0.0);
    const int steps = 20000;
    // RK4 sub-steps of ω·h ≤ 1e-3 so its own error (∝ (ωh)⁴) is far below the tolerance.
    const int substeps = std::max(20, static_cast<int>(std::ceil(c.w_rad_s * c.dt_s / 1e-3)));
    Scalar worst = 0.0;
    for (int k = 0; k < steps; ++k) {
      const Scalar u =
          ((k / 1500) % 3 == 0 ? 1.7 : ((k / 1500) % 3 == 1 ? -0.9 : 0.25)) + 0.01 * ((k / 97) % 5);
      const Vector3 scale(1.0, c.w_rad_s, c.w_rad_s * c.w_rad_s);
      worst = std::max(worst, ((f.state() - rk).cwiseQuotient(scale)).cwiseAbs().maxCoeff());
      f.step(u);
      rk = test::rk4Interval(rk, u, c.w_rad_s, c.dt_s, substeps);
    }
    EXPECT_LT(worst, 1e-11) << "w=" << c.w_rad_s << " dt=" << c.dt_s;
  }
}

TEST(ThirdOrderFilterTest, SettlesToTheInputWithoutOvershoot) {
  // Residual of the step response at ωt: e^{−ωt}(1 + ωt + (ωt)²/2): 3.9e-5 at 15, 2.4e-10 at 28.
  const Scalar w = 0.5;
  const Scalar dt = 0.001;
  const Scalar u = 3.7;
  ThirdOrderFilter f;
  f.init(w, dt, 0.0);
  const int settle_steps = static_cast<int>(std::lround(28.0 / (w * dt)));
  Scalar max_y = 0.0;
  for (int k = 0; k < settle_steps; ++k) {
    f.step(u);
    max_y = std::max(max_y, f.value());
  }
  EXPECT_LE(max_y, u);  // critically damped: monotone, no overshoot
  EXPECT_NEAR(f.value(), u, 1e-9 * u);
  for (int k = 0; k < settle_steps; ++k) {
    f.step(u);
  }
  EXPECT_NEAR(f.value(), u, 1e-12 * u);
  EXPECT_NEAR(f.rate(), 0.0, 1e-12);
  EXPECT_NEAR(f.acceleration(), 0.0, 1e-12);
}

TEST(ThirdOrderFilterTest, InitPutsTheFilterAtRest) {
  ThirdOrderFilter f;
  f.init(0.5, 0.001, -2.25);
  EXPECT_EQ(f.state(), Vector3(-2.25, 0.0, 0.0));
  f.step(-2.25);
  EXPECT_NEAR(f.value(), -2.25, 1e-15);
  EXPECT_NEAR(f.rate(), 0.0, 1e-15);
  EXPECT_NEAR(f.acceleration(), 0.0, 1e-15);
}

TEST(ThirdOrderFilterTest, BadBandwidthOrStepIsClampedAndStaysFinite) {
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  for (const Scalar w : {0.0, -1.0, nan, 1e9, inf, 0.5}) {
    for (const Scalar dt : {0.0, -0.001, nan, 1e6, inf, 0.001}) {
      ThirdOrderFilter f;
      f.init(w, dt, 1.0);
      EXPECT_TRUE(f.phi().allFinite() && f.gamma().allFinite()) << "w=" << w << " dt=" << dt;
      EXPECT_GE(f.bandwidthRadS(), kMinFilterBandwidth_rad_s);
      EXPECT_LE(f.bandwidthRadS(), kMaxFilterBandwidth_rad_s);
      EXPECT_GE(f.stepS(), kMinFilterStep_s);
      EXPECT_LE(f.stepS(), kMaxFilterStep_s);
      for (int k = 0; k < 100; ++k) {
        f.step(k % 10 < 5 ? 2.0 : -2.0);
      }
      EXPECT_TRUE(f.state().allFinite()) << "w=" << w << " dt=" << dt;
      EXPECT_LE(std::abs(f.value()), 2.0 + 1e-9);
    }
  }
  EXPECT_EQ(ThirdOrderFilter::clampBandwidth(-3.0), kMinFilterBandwidth_rad_s);
  EXPECT_EQ(ThirdOrderFilter::clampBandwidth(0.7), 0.7);
  EXPECT_EQ(ThirdOrderFilter::clampStep(0.0), kMinFilterStep_s);
  EXPECT_EQ(ThirdOrderFilter::clampStep(0.002), 0.002);
}

}  // namespace
}  // namespace auv::core
