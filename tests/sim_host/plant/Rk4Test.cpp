// Rk4Test.cpp — the generic RK4 integrator: 4th-order convergence on ODEs with known solutions,
// correct time argument, sub-stepping, and no heap use (Eigen's runtime no-malloc check).
// EIGEN_RUNTIME_NO_MALLOC comes from auv_core (PUBLIC compile definition).
#include "sim_host/plant/Rk4.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace auv::sim {
namespace {

using Vector2 = Eigen::Matrix<double, 2, 1>;
using Vector1 = Eigen::Matrix<double, 1, 1>;

// Harmonic oscillator ẍ = −ω²x: x(t) = cos ωt, ẋ = −ω sin ωt for x(0) = 1, ẋ(0) = 0.
constexpr double kOmega_radps = 2.0;
Vector2 oscillator(double /*t*/, const Vector2& x) {
  return Vector2(x[1], -kOmega_radps * kOmega_radps * x[0]);
}

double oscillatorError(double h, int steps) {
  Vector2 x(1.0, 0.0);
  for (int k = 0; k < steps; ++k) {
    x = rk4Step(oscillator, k * h, x, h);
  }
  const double t = h * steps;
  return (x - Vector2(std::cos(kOmega_radps * t), -kOmega_radps * std::sin(kOmega_radps * t))).norm();
}

TEST(Rk4Test, OscillatorErrorShrinksWithFourthPowerOfStep) {
  // Same end time T = 2 s with h, h/2, h/4: error ratios → 2⁴ = 16.
  const double e1 = oscillatorError(0.1, 20);
  const double e2 = oscillatorError(0.05, 40);
  const double e3 = oscillatorError(0.025, 80);
  EXPECT_LT(e1, 1e-3);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.15);
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.1);
}

TEST(Rk4Test, UsesTheTimeArgumentOfEachStage) {
  // ẋ = t³ from x(0) = 0: x(t) = t⁴/4. RK4 on a pure quadrature is Simpson's rule, exact for cubics.
  const auto f = [](double t, const Vector1& /*x*/) { return Vector1(t * t * t); };
  Vector1 x = Vector1::Zero();
  const double h = 0.25;
  for (int k = 0; k < 8; ++k) {
    x = rk4Step(f, k * h, x, h);
  }
  EXPECT_NEAR(x[0], 16.0 / 4.0, 1e-13);  // t = 2
}

TEST(Rk4Test, SubStepsEqualRepeatedSteps) {
  // Time-varying right-hand side, so the sub-step start times matter: ẋ = cos(t)·x.
  const auto f = [](double t, const Vector1& x) { return Vector1(std::cos(t) * x[0]); };
  const double t0 = 1.0;
  const double h = 0.02;
  const double dt = h / 5.0;
  Vector1 manual = Vector1::Ones();
  for (int k = 0; k < 5; ++k) {
    manual = rk4Step(f, t0 + k * dt, manual, dt);
  }
  EXPECT_EQ(rk4Integrate(f, t0, Vector1(Vector1::Ones()), h, 5), manual);
  EXPECT_NEAR(manual[0], std::exp(std::sin(t0 + h) - std::sin(t0)), 1e-14);
  // sub_steps < 1 is one step.
  EXPECT_EQ(rk4Integrate(f, t0, Vector1(Vector1::Ones()), h, 0), rk4Step(f, t0, Vector1(Vector1::Ones()), h));
}

TEST(Rk4Test, StepDoesNotAllocate) {
  using Vector12 = Eigen::Matrix<double, 12, 1>;
  const auto f = [](double /*t*/, const Vector12& x) { return Vector12(-x); };
  Vector12 x = Vector12::Ones();
  Eigen::internal::set_is_malloc_allowed(false);
  x = rk4Integrate(f, 0.0, x, 0.1, 10);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_NEAR(x[0], std::exp(-0.1), 1e-9);
}

}  // namespace
}  // namespace auv::sim
