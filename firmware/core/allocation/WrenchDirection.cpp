// WrenchDirection.cpp — scaled wrench norm and direction angle (see the header for the conventions).
#include "core/allocation/WrenchDirection.hpp"

#include <cmath>
#include <numbers>

namespace auv::core {
namespace {

Vector6 scaled(const Vector6& w, Scalar characteristic_length_m) {
  const Scalar l_m = (std::isfinite(characteristic_length_m) && characteristic_length_m > 0.0)
                         ? characteristic_length_m
                         : 1.0;
  Vector6 s = w;
  s.tail<3>() /= l_m;
  return s;
}

}  // namespace

Scalar scaledWrenchNorm(const Vector6& w, Scalar characteristic_length_m) {
  return scaled(w, characteristic_length_m).norm();
}

Scalar wrenchDirectionErrorRad(const Vector6& requested, const Vector6& achieved,
                               Scalar characteristic_length_m) {
  const Vector6 r = scaled(requested, characteristic_length_m);
  const Vector6 a = scaled(achieved, characteristic_length_m);
  const Scalar r_norm = r.norm();
  const Scalar a_norm = a.norm();
  if (r_norm <= kWrenchZeroNorm) {
    return a_norm <= kWrenchZeroNorm ? 0.0 : std::numbers::pi;
  }
  if (a_norm <= kWrenchZeroNorm) {
    return 0.5 * std::numbers::pi;
  }
  const Vector6 r_hat = r / r_norm;
  const Vector6 a_hat = a / a_norm;
  return 2.0 * std::atan2((a_hat - r_hat).norm(), (a_hat + r_hat).norm());
}

}  // namespace auv::core
