// FilterTestSupport.hpp — independent references for the reference-filter tests: the continuous ODE of
// ω³/(s+ω)³ in phase-variable form, a fine-step RK4 of it with a held input, a scaling-and-squaring
// Taylor matrix exponential in long double, and the closed-form unit-step response.
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "core/Types.hpp"

namespace auv::core::test {

/// ẋ = A x + B u for x = [y ẏ ÿ].
inline Vector3 filterOde(const Vector3& x, Scalar u, Scalar w) {
  return Vector3(x(1), x(2), w * w * w * (u - x(0)) - 3.0 * w * w * x(1) - 3.0 * w * x(2));
}

/// One interval dt with u held, integrated by RK4 with `substeps` equal sub-steps.
inline Vector3 rk4Interval(const Vector3& x0, Scalar u, Scalar w, Scalar dt, int substeps) {
  const Scalar h = dt / static_cast<Scalar>(substeps);
  Vector3 x = x0;
  for (int i = 0; i < substeps; ++i) {
    const Vector3 k1 = filterOde(x, u, w);
    const Vector3 k2 = filterOde(x + 0.5 * h * k1, u, w);
    const Vector3 k3 = filterOde(x + 0.5 * h * k2, u, w);
    const Vector3 k4 = filterOde(x + h * k3, u, w);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

using Matrix4L = Eigen::Matrix<long double, 4, 4>;

/// exp([A B; 0 0]·dt) by a 40-term Taylor series after scaling to norm < 0.25, then squaring, in long
/// double. The top-left 3×3 block is Φ, the top-right column is Γ (Van Loan).
inline Matrix4L augmentedExponential(Scalar w_d, Scalar dt_d) {
  const long double w = w_d;
  Matrix4L m = Matrix4L::Zero();
  m(0, 1) = 1.0L;
  m(1, 2) = 1.0L;
  m(2, 0) = -w * w * w;
  m(2, 1) = -3.0L * w * w;
  m(2, 2) = -3.0L * w;
  m(2, 3) = w * w * w;
  m *= static_cast<long double>(dt_d);
  int squarings = 0;
  long double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.25L && squarings < 60) {
    m *= 0.5L;
    norm *= 0.5L;
    ++squarings;
  }
  Matrix4L result = Matrix4L::Identity();
  Matrix4L term = Matrix4L::Identity();
  for (int k = 1; k <= 40; ++k) {
    term = (term * m) / static_cast<long double>(k);
    result += term;
  }
  for (int i = 0; i < squarings; ++i) {
    result = (result * result).eval();
  }
  return result;
}

/// Unit-step response of ω³/(s+ω)³ from rest: [y ẏ ÿ] at time t.
inline Vector3 unitStepResponse(Scalar w, Scalar t) {
  const Scalar h = w * t;
  const Scalar e = std::exp(-h);
  return Vector3(1.0 - e * (1.0 + h + 0.5 * h * h), 0.5 * w * h * h * e, w * w * e * (h - 0.5 * h * h));
}

}  // namespace auv::core::test
