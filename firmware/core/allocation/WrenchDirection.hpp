// WrenchDirection.hpp — the metric that says how far an achieved wrench points away from the requested one.
// Forces [N] and moments [N m] are put on one scale by dividing moments by a characteristic lever arm L [m]:
// w̃ = [X Y Z K/L M/L N/L] [N]. Used by ControlAllocator to choose among saturated solutions and by tests.
#pragma once

#include "core/Types.hpp"

namespace auv::core {

/// Angle [rad] between S·requested and S·achieved, S = diag(1, 1, 1, 1/L, 1/L, 1/L), computed as
/// 2·atan2(‖â − r̂‖, ‖â + r̂‖) (accurate at small angles). Conventions for zero vectors (below
/// kWrenchZeroNorm in the scaled norm): requested 0 → 0 if achieved is 0, else π; achieved 0 with requested
/// ≠ 0 → π/2 ("no progress", better than pushing the wrong way). L ≤ 0 or non-finite → L = 1 m. O(1).
[[nodiscard]] Scalar wrenchDirectionErrorRad(const Vector6& requested, const Vector6& achieved,
                                             Scalar characteristic_length_m);

/// ‖S·w‖ with the same S [N]. O(1).
[[nodiscard]] Scalar scaledWrenchNorm(const Vector6& w, Scalar characteristic_length_m);

inline constexpr Scalar kWrenchZeroNorm = 1e-12;  //!< scaled norm treated as a zero wrench [N]

}  // namespace auv::core
