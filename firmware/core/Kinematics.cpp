// Kinematics.cpp — see Kinematics.hpp.
#include "core/Kinematics.hpp"

#include <cmath>
#include <numbers>

namespace auv::core {

Matrix3 rotationZyx(Scalar roll_rad, Scalar pitch_rad, Scalar yaw_rad) {
  const Scalar cphi = std::cos(roll_rad);
  const Scalar sphi = std::sin(roll_rad);
  const Scalar cth = std::cos(pitch_rad);
  const Scalar sth = std::sin(pitch_rad);
  const Scalar cpsi = std::cos(yaw_rad);
  const Scalar spsi = std::sin(yaw_rad);
  Matrix3 r;
  r << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,  //
      spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,   //
      -sth, cth * sphi, cth * cphi;
  return r;
}

Matrix3 eulerRateTransform(Scalar roll_rad, Scalar pitch_rad) {
  const Scalar cphi = std::cos(roll_rad);
  const Scalar sphi = std::sin(roll_rad);
  Scalar cth = std::cos(pitch_rad);
  const Scalar sth = std::sin(pitch_rad);
  if (std::abs(cth) < kMinCosPitch) {
    cth = std::copysign(kMinCosPitch, cth);
  }
  Matrix3 t;
  t << 1.0, sphi * sth / cth, cphi * sth / cth,  //
      0.0, cphi, -sphi,                          //
      0.0, sphi / cth, cphi / cth;
  return t;
}

Matrix6J jacobian(const Vector6& eta) {
  Matrix6J j = Matrix6J::Zero();
  j.topLeftCorner<3, 3>() = rotationZyx(eta[kRoll], eta[kPitch], eta[kYaw]);
  j.bottomRightCorner<3, 3>() = eulerRateTransform(eta[kRoll], eta[kPitch]);
  return j;
}

Vector6 etaDot(const Vector6& eta, const Vector6& nu) {
  Vector6 d;
  d.head<3>().noalias() = rotationZyx(eta[kRoll], eta[kPitch], eta[kYaw]) * nu.head<3>();
  d.tail<3>().noalias() = eulerRateTransform(eta[kRoll], eta[kPitch]) * nu.tail<3>();
  return d;
}

Scalar wrapAngle(Scalar angle_rad) {
  constexpr Scalar kPi = std::numbers::pi_v<Scalar>;
  constexpr Scalar kTwoPi = 2.0 * kPi;
  // remainder() gives [−π, π]; fold −π onto +π so the range is (−π, π].
  Scalar wrapped = std::remainder(angle_rad, kTwoPi);
  if (wrapped <= -kPi) {
    wrapped += kTwoPi;
  }
  return wrapped;
}

Vector6 trackingError(const Vector6& eta_d, const Vector6& eta) {
  Vector6 e = eta_d - eta;
  e[kRoll] = wrapAngle(e[kRoll]);
  e[kYaw] = wrapAngle(e[kYaw]);
  return e;
}

}  // namespace auv::core
