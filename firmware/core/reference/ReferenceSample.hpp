// ReferenceSample.hpp — one sample of the desired trajectory: ηd, η̇d, η̈d (earth-fixed, exact, not
// differentiated numerically).
#pragma once

#include "core/Types.hpp"

namespace auv::core {

struct ReferenceSample {
  Vector6 eta_d = Vector6::Zero();       //!< [m, rad]
  Vector6 eta_d_dot = Vector6::Zero();   //!< [m/s, rad/s]
  Vector6 eta_d_ddot = Vector6::Zero();  //!< [m/s², rad/s²]
};

}  // namespace auv::core
