// AllocationTestLayouts.hpp — the layouts the allocation tests share: BlueROV2 Heavy (8 × T200,
// docs/bluerov2-heavy.md §2.5) and the same geometry with quadratic (k|n|n) curves, plus helpers.
#pragma once

#include <cmath>
#include <random>

#include "core/allocation/ThrusterParams.hpp"

namespace auv::core::test {

// Measured T200 full-command thrust and deadband, uf-mil/mil2 PR #570 (docs/allocation.md §6).
inline constexpr Scalar kT200ForwardN = 51.5;  //!< [N]
inline constexpr Scalar kT200ReverseN = 39.9;  //!< [N]
inline constexpr Scalar kT200Deadband = 0.07;  //!< [-]

/// BlueROV2 Heavy geometry (von Benzon et al. 2022 Table A1 via docs/bluerov2-heavy.md §2.5), body FRD about
/// CO.
inline ThrusterLayout blueRov2Heavy(ThrustCurveKind curve = ThrustCurveKind::kT200) {
  const Scalar h = 1.0 / std::sqrt(2.0);
  const Vector3 pos[8] = {{0.156, 0.111, 0.085},   {0.156, -0.111, 0.085}, {-0.156, 0.111, 0.085},
                          {-0.156, -0.111, 0.085}, {0.12, 0.218, 0.0},     {0.12, -0.218, 0.0},
                          {-0.12, 0.218, 0.0},     {-0.12, -0.218, 0.0}};
  const Vector3 dir[8] = {{h, -h, 0.0},     {h, h, 0.0},      {-h, -h, 0.0},    {-h, h, 0.0},
                          {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}};
  ThrusterLayout l;
  l.count = 8;
  for (int i = 0; i < 8; ++i) {
    ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    t.position_m = pos[i];
    t.direction = dir[i];
    t.curve = curve;
    t.max_forward_thrust_n = kT200ForwardN;
    t.max_reverse_thrust_n = kT200ReverseN;
    t.deadband_command = kT200Deadband;
  }
  return l;
}

/// Same geometry, quadratic curves with other asymmetric limits, some thrusters wired reversed.
inline ThrusterLayout quadraticHeavy() {
  ThrusterLayout l = blueRov2Heavy(ThrustCurveKind::kQuadratic);
  for (int i = 0; i < 8; ++i) {
    ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    t.max_forward_thrust_n = 40.0 + 2.0 * i;
    t.max_reverse_thrust_n = 25.0 + 1.5 * i;
    t.deadband_command = 0.05;
    t.direction_sign = (i == 5 || i == 6) ? -1.0 : 1.0;  // T6, T7 reversed (docs/bluerov2-heavy.md §3)
  }
  return l;
}

/// Six thrusters, exactly actuated (null space 0): three along the axes at the origin offsets.
inline ThrusterLayout sixThrusterCube() {
  ThrusterLayout l;
  l.count = 6;
  const Vector3 pos[6] = {{0.0, 0.2, 0.0},  {0.0, -0.2, 0.0}, {0.2, 0.0, 0.0},
                          {-0.2, 0.0, 0.0}, {0.0, 0.2, 0.0},  {0.2, 0.0, 0.0}};
  const Vector3 dir[6] = {{1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  for (int i = 0; i < 6; ++i) {
    ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    t.position_m = pos[i];
    t.direction = dir[i];
    t.curve = ThrustCurveKind::kQuadratic;
    t.max_forward_thrust_n = 30.0;
    t.max_reverse_thrust_n = 20.0;
  }
  return l;
}

/// `l` with every thruster's position (x, y within ±0.3 m, z within ±0.2 m) and direction (a random unit
/// vector) drawn from rng: the random 8-thruster geometries of the equivalence tests.
inline ThrusterLayout randomGeometry(ThrusterLayout l, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 8; ++i) {
    ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    t.position_m = Vector3(0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng));
    t.direction = Vector3(u(rng), u(rng), u(rng)).normalized();
  }
  return l;
}

}  // namespace auv::core::test
