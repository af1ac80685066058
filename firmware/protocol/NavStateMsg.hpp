// NavStateMsg.hpp — the vehicle state the controller needs each tick (frame NavState, DBC 0x110):
// earth-fixed pose η and body velocity ν (Fossen's notation, NED, ZYX Euler angles) and the tick of the
// navigation source, which the controller echoes in ThrusterCmd for lock-step HIL.
#pragma once

#include <cstdint>

#include "protocol/WireTypes.hpp"

namespace auv::protocol {

struct NavStateMsg {
  WireVector6 eta = WireVector6::Zero();  //!< [x y z [m], φ θ ψ [rad]]; φ, ψ on the wire in (−π, π]
  WireVector6 nu = WireVector6::Zero();   //!< [u v w [m/s], p q r [rad/s]]
  std::uint32_t tick = 0U;                //!< navigation sample number (source's 1 kHz tick)
};

}  // namespace auv::protocol
