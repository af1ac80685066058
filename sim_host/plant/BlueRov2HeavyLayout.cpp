// BlueRov2HeavyLayout.cpp — see BlueRov2HeavyLayout.hpp.
#include "sim_host/plant/BlueRov2HeavyLayout.hpp"

#include <cmath>

namespace auv::sim {

using core::Vector3;

core::ThrusterLayout blueRov2HeavyLayout() {
  namespace brh = bluerov2heavy;
  const Scalar h = 1.0 / std::sqrt(2.0);  // 45° vectored horizontal thrusters
  const Scalar hx = brh::kHorizontalX_m;
  const Scalar hy = brh::kHorizontalY_m;
  const Scalar hz = brh::kHorizontalZ_m;
  const Scalar vx = brh::kVerticalX_m;
  const Scalar vy = brh::kVerticalY_m;
  const Scalar vz = brh::kVerticalZ_m;
  // docs/bluerov2-heavy.md §2.5: positions (body FRD) and positive-command directions.
  const Vector3 positions[brh::kThrusterCount] = {
      {hx, hy, hz}, {hx, -hy, hz}, {-hx, hy, hz}, {-hx, -hy, hz},  // T1…T4
      {vx, vy, vz}, {vx, -vy, vz}, {-vx, vy, vz}, {-vx, -vy, vz},  // T5…T8
  };
  const Vector3 directions[brh::kThrusterCount] = {
      {h, -h, 0.0},     {h, h, 0.0},      {-h, -h, 0.0},    {-h, h, 0.0},      // T1…T4
      {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0}, {0.0, 0.0, -1.0},  // T5…T8
  };
  core::ThrusterLayout layout;
  layout.count = brh::kThrusterCount;
  for (int i = 0; i < brh::kThrusterCount; ++i) {
    core::ThrusterParams& t = layout.thrusters[static_cast<std::size_t>(i)];
    t.position_m = positions[i];
    t.direction = directions[i];
    t.direction_sign = 1.0;
    t.max_forward_thrust_n = brh::kT200MaxThrust_n;
    t.max_reverse_thrust_n = brh::kT200MaxThrust_n;
    t.deadband_command = 0.0;
    t.rate_limit_n_per_s = 0.0;
    t.curve = core::ThrustCurveKind::kT200;
  }
  return layout;
}

}  // namespace auv::sim
