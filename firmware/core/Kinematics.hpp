// Kinematics.hpp — Fossen's 6-DOF kinematics for ZYX Euler angles in NED: η̇ = J(η) ν,
// J = blockdiag(R_zyx(φ,θ,ψ), T_zyx(φ,θ)) (Fossen 2021 §2.2, MSS eulerang/Rzyx/Tzyx), plus angle wrapping.
#pragma once

#include "core/Types.hpp"

namespace auv::core {

using Matrix6J = Matrix6;

/// Smallest |cos θ| used in T_zyx (θ = ±90° is the Euler singularity). [-]
inline constexpr Scalar kMinCosPitch = 1e-6;

/// The sines and cosines of the ZYX Euler angles of one pose. Evaluated once, they serve R_zyx, T_zyx and
/// a plant's restoring forces alike (the simulator needs all three at every RK4 stage): the functions below
/// that take an EulerTrig give the same bits as their angle forms, without evaluating sin and cos again.
struct EulerTrig {
  Scalar sphi{};  //!< sin φ
  Scalar cphi{};  //!< cos φ
  Scalar sth{};   //!< sin θ
  Scalar cth{};   //!< cos θ
  Scalar spsi{};  //!< sin ψ
  Scalar cpsi{};  //!< cos ψ
};

/// sin and cos of roll, pitch and yaw [rad]. O(1).
[[nodiscard]] EulerTrig eulerTrig(Scalar roll_rad, Scalar pitch_rad, Scalar yaw_rad);
/// The same for η = [x y z φ θ ψ] ([m], [rad]). O(1).
[[nodiscard]] EulerTrig eulerTrig(const Vector6& eta);

/// Body → NED rotation R_zyx(φ, θ, ψ). Angles [rad]. O(1).
[[nodiscard]] Matrix3 rotationZyx(Scalar roll_rad, Scalar pitch_rad, Scalar yaw_rad);
[[nodiscard]] Matrix3 rotationZyx(const EulerTrig& trig);

/// Angular-velocity transform T_zyx(φ, θ): [φ̇ θ̇ ψ̇]ᵀ = T ω. |cos θ| is floored at kMinCosPitch
/// (sign kept) so the result stays finite at the singularity. O(1).
[[nodiscard]] Matrix3 eulerRateTransform(Scalar roll_rad, Scalar pitch_rad);
/// The same from the sines and cosines (the yaw entries are not used). O(1).
[[nodiscard]] Matrix3 eulerRateTransform(const EulerTrig& trig);

/// J(η) with η = [x y z φ θ ψ] ([m], [rad]). O(1).
[[nodiscard]] Matrix6J jacobian(const Vector6& eta);

/// η̇ = J(η)ν by its two blocks (R·v, T·ω) without forming the 6×6 J: the simulator calls it four times per
/// RK4 step. Equal to jacobian(eta) * nu up to round-off. O(1).
[[nodiscard]] Vector6 etaDot(const Vector6& eta, const Vector6& nu);
/// The same for the pose whose sines and cosines `trig` holds. O(1).
[[nodiscard]] Vector6 etaDot(const EulerTrig& trig, const Vector6& nu);

/// Wrap an angle to (−π, π]. Bounded: no loops. [rad]
[[nodiscard]] Scalar wrapAngle(Scalar angle_rad);

/// Tracking error e = ηd − η [m, rad], the one definition every controller and the metrics use: roll e₃ and
/// yaw e₅ wrapped to (−π, π] (they go round); x, y, z and pitch e₄ are plain differences (pitch lives in
/// (−π/2, π/2), where ZYX Euler angles are defined, so it never goes round). O(1).
[[nodiscard]] Vector6 trackingError(const Vector6& eta_d, const Vector6& eta);

}  // namespace auv::core
