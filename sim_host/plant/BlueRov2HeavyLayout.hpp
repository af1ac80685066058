// BlueRov2HeavyLayout.hpp — the BlueROV2 Heavy thruster layout (8 × Blue Robotics T200,
// docs/bluerov2-heavy.md §2.5) as a core::ThrusterLayout, so tests and the simulator's defaults need no
// config file. The TOML file in config/vehicles/ (written separately) must carry the same numbers.
#pragma once

#include "core/Types.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::sim {

using core::Scalar;

namespace bluerov2heavy {

inline constexpr int kThrusterCount = 8;
/// Horizontal thrusters T1…T4: |x|, |y|, z of the mounting point (body FRD, about CO) [m],
/// von Benzon et al. 2022 via ViktorNfa/bluerov2_dynamics @aafc093b (`fossen/BlueROV2.py`).
inline constexpr Scalar kHorizontalX_m = 0.156;
inline constexpr Scalar kHorizontalY_m = 0.111;
inline constexpr Scalar kHorizontalZ_m = 0.085;
/// Vertical thrusters T5…T8: |x|, |y|, z [m], same source.
inline constexpr Scalar kVerticalX_m = 0.12;
inline constexpr Scalar kVerticalY_m = 0.218;
inline constexpr Scalar kVerticalZ_m = 0.0;
/// T200 polynomial at full command, F(±1) = ±30.4 N (von Benzon 2022; docs/allocation.md §6). [N]
inline constexpr Scalar kT200MaxThrust_n = 30.4;

}  // namespace bluerov2heavy

/// 8 thrusters, T200 curve (symmetric polynomial, no extra deadband, direction_sign +1: the positive
/// directions of docs/bluerov2-heavy.md §2.5 are encoded in `direction`), no rate limit. Max thrust ±30.4 N =
/// F_vB(±1) as in docs/bluerov2-heavy.md §2.6 (core::commandToThrust normalises the T200 polynomial by its
/// peak, so command ±1 gives exactly this). B follows from core::buildEffectiveness(layout).
[[nodiscard]] core::ThrusterLayout blueRov2HeavyLayout();

}  // namespace auv::sim
