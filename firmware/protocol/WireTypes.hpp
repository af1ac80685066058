// WireTypes.hpp — the protocol's own fixed-size vocabulary, so the codecs depend on Eigen and the HAL's frame
// type only, not on the control core. The vector types are the same Eigen types the core uses (a 6-vector of
// doubles, one double per thruster slot), so a decoded message is handed to the law without a copy or a cast;
// firmware/app checks at compile time that the sizes agree with the core's (ControllerNode.cpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace auv::protocol {

inline constexpr int kWireDof = 6;            //!< [x y z φ θ ψ] / [u v w p q r]
inline constexpr int kWireThrusterSlots = 8;  //!< thruster slots in ThrusterCmd and EscFeedback
using WireVector6 = Eigen::Matrix<double, kWireDof, 1>;
using WireThrusterVector = Eigen::Matrix<double, kWireThrusterSlots, 1>;

/// Indices into η and ν on the wire (Fossen's order, as in the core).
enum WireDof : int { kWireX = 0, kWireY = 1, kWireZ = 2, kWireRoll = 3, kWirePitch = 4, kWireYaw = 5 };

/// The principal value of an angle in (−π, π] [rad]: what NavState carries for φ and ψ. The same
/// operations as core::wrapAngle (remainder by 2π, −π folded onto +π), so both give the same bits
/// (tests/app/WireTypesTest.cpp checks it). |angle| < π is returned as it is without the libm call: the
/// exact quotient by 2π is then below one half, so remainder() returns the angle itself.
[[nodiscard]] inline double principalAngle(double angle_rad) {
  constexpr double kPi = std::numbers::pi_v<double>;
  constexpr double kTwoPi = 2.0 * kPi;
  if (std::abs(angle_rad) < kPi) {
    return angle_rad;
  }
  double wrapped = std::remainder(angle_rad, kTwoPi);
  if (wrapped <= -kPi) {
    wrapped += kTwoPi;
  }
  return wrapped;
}

}  // namespace auv::protocol
