// ThrusterEffectiveness.hpp — the geometry half of allocation (SPEC §2.3): thruster positions and unit
// directions in the body frame → effectiveness matrix B (wrench = B · thrust), and its rank over a subset
// of thrusters. Kept apart from the solver (ControlAllocator) like PX4's ActuatorEffectiveness.
#pragma once

#include <cstdint>

#include "core/Types.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::core {

/// Bit i set ⇔ thruster i takes part. kMaxThrusters ≤ 32 (static_assert in the .cpp).
using ThrusterMask = std::uint32_t;

/// Mask with the first `count` bits set (count clamped to [0, kMaxThrusters]). O(1).
[[nodiscard]] ThrusterMask firstThrustersMask(int count);

/// Column i = [d_i; r_i × d_i] for i < layout.count (d_i = direction, r_i = position_m; thrust along d_i
/// [N] → [X Y Z] [N] and [K M N] [N m]); columns ≥ count are zero. direction_sign is not part of B: it acts
/// in the thrust curve (B maps thrust along `direction`). O(kMaxThrusters).
[[nodiscard]] EffectivenessMatrix buildEffectiveness(const ThrusterLayout& layout);

/// Rank of B restricted to the columns in `mask`, by a fixed-size JacobiSVD (no heap) with relative
/// singular-value threshold kEffectivenessRankTolerance. O(1) (fixed 6×8 decomposition).
[[nodiscard]] int effectivenessRank(const EffectivenessMatrix& b, ThrusterMask mask);

/// Singular values below this fraction of the largest one count as zero [-].
inline constexpr Scalar kEffectivenessRankTolerance = 1e-9;

/// Geometry check: 1 ≤ count ≤ kMaxThrusters, finite positions, ‖direction‖ = 1 within 1e-6, and every used
/// thruster's curve valid (thrustCurveValid). O(kMaxThrusters).
[[nodiscard]] bool layoutValid(const ThrusterLayout& layout);

/// RMS distance of the used thrusters from the origin [m] (0 for an empty layout). O(kMaxThrusters).
[[nodiscard]] Scalar rmsLeverArm(const ThrusterLayout& layout);

}  // namespace auv::core
