// ThrustCurve.hpp — the static thrust curve of one thruster and its inverse (docs/allocation.md §5):
// normalised ESC command c ∈ [−1, 1] (what goes on the bus) ↔ thrust along the thruster's `direction` [N].
// Shared by the allocator (inverse) and the simulator's thruster model (forward), so both agree exactly.
// Deadband model, T200 shape (monotone envelope of the von Benzon polynomial) and sign conventions are
// documented at the top of ThrustCurve.cpp.
#pragma once

#include "core/allocation/ThrusterParams.hpp"

namespace auv::core {

/// Thrust [N] along p.direction produced by command c (clamped to [−1, 1]); includes deadband,
/// forward/reverse asymmetry and direction_sign. O(1).
[[nodiscard]] Scalar commandToThrust(const ThrusterParams& p, Scalar command);

/// Command in [−1, 1] that produces thrust_n [N] along p.direction; thrust outside the achievable range is
/// clamped to it; zero thrust gives command 0; non-zero thrust gives |command| > deadband. O(1), bounded
/// iterations for curves without a closed-form inverse.
[[nodiscard]] Scalar thrustToCommand(const ThrusterParams& p, Scalar thrust_n);

/// True if the curve parameters are usable: max_forward/max_reverse finite and > 0, deadband in [0, 1),
/// direction_sign exactly ±1, rate limit finite and ≥ 0, known curve kind. O(1).
[[nodiscard]] bool thrustCurveValid(const ThrusterParams& p);

/// Achievable thrust range along p.direction [N]: min ≤ 0 ≤ max (direction_sign applied). O(1).
[[nodiscard]] Scalar minThrust(const ThrusterParams& p);
[[nodiscard]] Scalar maxThrust(const ThrusterParams& p);

}  // namespace auv::core
