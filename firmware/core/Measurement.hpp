// Measurement.hpp — what the navigation source tells the controller each tick.
#pragma once

#include "core/Types.hpp"

namespace auv::core {

struct Measurement {
  Vector6 eta = Vector6::Zero();  //!< NED pose [x y z (m), φ θ ψ (rad)]
  Vector6 nu = Vector6::Zero();   //!< body velocity [u v w (m/s), p q r (rad/s)]
};

}  // namespace auv::core
