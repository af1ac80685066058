// TestLayouts.hpp — small, fixed thruster layouts for core tests that must not depend on config files.
#pragma once

#include <cmath>

#include "core/allocation/ThrusterParams.hpp"

namespace auv::core::test {

/// A fully actuated, redundant 8-thruster layout of the BlueROV2 Heavy's shape (docs/bluerov2-heavy.md §2.5),
/// with quadratic thrust curves and a rate limit so that every allocation path is exercised.
inline ThrusterLayout eightThrusterLayout(Scalar max_fwd_n = 40.0, Scalar max_rev_n = 32.0,
                                          Scalar rate_n_per_s = 0.0) {
  ThrusterLayout layout{};
  const Scalar s = 1.0 / std::sqrt(2.0);
  const Vector3 pos[8] = {{0.156, 0.111, 0.085},   {0.156, -0.111, 0.085}, {-0.156, 0.111, 0.085},
                          {-0.156, -0.111, 0.085}, {0.12, 0.218, 0.0},     {0.12, -0.218, 0.0},
                          {-0.12, 0.218, 0.0},     {-0.12, -0.218, 0.0}};
  const Vector3 dir[8] = {{s, -s, 0.0},     {s, s, 0.0},      {-s, -s, 0.0},    {-s, s, 0.0},
                          {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}};
  for (int i = 0; i < 8; ++i) {
    ThrusterParams& t = layout.thrusters[static_cast<std::size_t>(i)];
    t.position_m = pos[i];
    t.direction = dir[i];
    t.direction_sign = 1.0;
    t.max_forward_thrust_n = max_fwd_n;
    t.max_reverse_thrust_n = max_rev_n;
    t.deadband_command = 0.05;
    t.rate_limit_n_per_s = rate_n_per_s;
    t.curve = ThrustCurveKind::kQuadratic;
  }
  layout.count = 8;
  return layout;
}

}  // namespace auv::core::test
