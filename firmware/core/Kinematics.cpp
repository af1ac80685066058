// Kinematics.cpp — see Kinematics.hpp.
#include "core/Kinematics.hpp"

#include <cmath>
#include <numbers>

namespace auv::core {

EulerTrig eulerTrig(Scalar roll_rad, Scalar pitch_rad, Scalar yaw_rad) {
  EulerTrig t;
  t.cphi = std::cos(roll_rad);
  t.sphi = std::sin(roll_rad);
  t.cth = std::cos(pitch_rad);
  t.sth = std::sin(pitch_rad);
  t.cpsi = std::cos(yaw_rad);
  t.spsi = std::sin(yaw_rad);
  return t;
}

EulerTrig eulerTrig(const Vector6& eta) {
  return eulerTrig(eta[kRoll], eta[kPitch], eta[kYaw]);
}

Matrix3 rotationZyx(const EulerTrig& trig) {
  const Scalar cphi = trig.cphi;
  const Scalar sphi = trig.sphi;
  const Scalar cth = trig.cth;
  const Scalar sth = trig.sth;
  const Scalar cpsi = trig.cpsi;
  const Scalar spsi = trig.spsi;
  Matrix3 r;
  r << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,  //
      spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,   //
      -sth, cth * sphi, cth * cphi;
  return r;
}

Matrix3 rotationZyx(Scalar roll_rad, Scalar pitch_rad, Scalar yaw_rad) {
  return rotationZyx(eulerTrig(roll_rad, pitch_rad, yaw_rad));
}

Matrix3 eulerRateTransform(const EulerTrig& trig) {
  const Scalar cphi = trig.cphi;
  const Scalar sphi = trig.sphi;
  Scalar cth = trig.cth;
  const Scalar sth = trig.sth;
  if (std::abs(cth) < kMinCosPitch) {
    cth = std::copysign(kMinCosPitch, cth);
  }
  Matrix3 t;
  t << 1.0, sphi * sth / cth, cphi * sth / cth,  //
      0.0, cphi, -sphi,                          //
      0.0, sphi / cth, cphi / cth;
  return t;
}

Matrix3 eulerRateTransform(Scalar roll_rad, Scalar pitch_rad) {
  EulerTrig trig;  // yaw is not used
  trig.cphi = std::cos(roll_rad);
  trig.sphi = std::sin(roll_rad);
  trig.cth = std::cos(pitch_rad);
  trig.sth = std::sin(pitch_rad);
  return eulerRateTransform(trig);
}

Matrix6J jacobian(const Vector6& eta) {
  const EulerTrig trig = eulerTrig(eta);
  Matrix6J j = Matrix6J::Zero();
  j.topLeftCorner<3, 3>() = rotationZyx(trig);
  j.bottomRightCorner<3, 3>() = eulerRateTransform(trig);
  return j;
}

Vector6 etaDot(const EulerTrig& trig, const Vector6& nu) {
  Vector6 d;
  d.head<3>().noalias() = rotationZyx(trig) * nu.head<3>();
  d.tail<3>().noalias() = eulerRateTransform(trig) * nu.tail<3>();
  return d;
}

Vector6 etaDot(const Vector6& eta, const Vector6& nu) {
  return etaDot(eulerTrig(eta), nu);
}

Scalar wrapAngle(Scalar angle_rad) {
  constexpr Scalar kPi = std::numbers::pi_v<Scalar>;
  constexpr Scalar kTwoPi = 2.0 * kPi;
  // |angle| < π is its own remainder (the exact quotient by 2π is below one half): no libm call.
  if (std::abs(angle_rad) < kPi) {
    return angle_rad;
  }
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
