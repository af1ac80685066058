// Rk4.hpp — classic fixed-step 4th-order Runge–Kutta for fixed-size Eigen state vectors, used by the
// plant simulators (docs/simulator.md §2: RK4 at ≥ 1 kHz with configurable sub-steps). Header-only, no heap:
// the stages are fixed-size temporaries. The callable is f(t, x) → ẋ with the same fixed-size type as x.
#pragma once

#include <Eigen/Core>

namespace auv::sim {

/// One RK4 step of size h [s] from (t, x). Requires a fixed-size Eigen vector type.
template <typename State, typename Derivative>
[[nodiscard]] State rk4Step(const Derivative& f, double t, const State& x, double h) {
  static_assert(State::SizeAtCompileTime != Eigen::Dynamic, "rk4Step needs a fixed-size state");
  const State k1 = f(t, x);
  const State x2 = x + (0.5 * h) * k1;
  const State k2 = f(t + 0.5 * h, x2);
  const State x3 = x + (0.5 * h) * k2;
  const State k3 = f(t + 0.5 * h, x3);
  const State x4 = x + h * k3;
  const State k4 = f(t + h, x4);
  State next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return next;
}

/// `sub_steps` RK4 steps of h/sub_steps each over [t, t + h] (e.g. a 1 kHz plant under a slower
/// controller tick). sub_steps < 1 is treated as 1. Bounded loop.
template <typename State, typename Derivative>
[[nodiscard]] State rk4Integrate(const Derivative& f, double t, const State& x, double h, int sub_steps) {
  const int n = sub_steps < 1 ? 1 : sub_steps;
  const double dt = h / static_cast<double>(n);
  State state = x;
  for (int i = 0; i < n; ++i) {
    state = rk4Step(f, t + static_cast<double>(i) * dt, state, dt);
  }
  return state;
}

}  // namespace auv::sim
