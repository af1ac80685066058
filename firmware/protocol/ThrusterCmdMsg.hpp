// ThrusterCmdMsg.hpp — normalised thruster commands from the controller to the ESCs (frame ThrusterCmd,
// DBC 0x100), with the navigation tick they answer (lock-step HIL) and an explicit readiness flag:
// ESCs output zero unless Readiness = Engaged (the idea of Cyphal/UDRAL's readiness register).
#pragma once

#include <cstdint>

#include "protocol/WireTypes.hpp"

namespace auv::protocol {

/// DBC VAL_ table of ThrusterCmd.Readiness.
enum class ThrusterReadiness : std::uint8_t {
  kStandby = 0,  //!< ESCs must output zero regardless of the command fields
  kEngaged = 1,  //!< ESCs follow the commands
};
inline constexpr std::uint8_t kThrusterReadinessMax = 1U;

struct ThrusterCmdMsg {
  WireThrusterVector command = WireThrusterVector::Zero();  //!< normalised [-1, 1] per thruster slot
  std::uint32_t nav_tick = 0U;                              //!< NavState.tick this command was computed from
  ThrusterReadiness readiness = ThrusterReadiness::kStandby;
};

}  // namespace auv::protocol
