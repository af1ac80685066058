// BusSchedule.hpp — the vehicle bus schedule: every frame of config/can/auv.dbc with its length, format
// and period (the DBC's GenMsgCycleTime), and the documented CAN FD bit rates. The bus-load test computes
// the worst-case load from this table and checks it against the DBC (config/can/README.md has the figures).
#pragma once

#include <array>
#include <cstdint>

#include "protocol/BusLoad.hpp"
#include "protocol/ControllerStatusCodec.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/ThrusterCmdCodec.hpp"

namespace auv::protocol {

inline constexpr std::uint32_t kNominalBitrate_bps = 1'000'000U;  //!< arbitration phase [bit/s]
inline constexpr std::uint32_t kDataBitrate_bps = 5'000'000U;     //!< CAN FD data phase, BRS [bit/s]
inline constexpr double kMaxBusLoad = 0.5;                        //!< budget, docs/protocol.md §6 [-]

template <typename Codec>
constexpr ScheduledFrame scheduled() {
  return ScheduledFrame{Codec::kId, Codec::kLength, Codec::kFd, Codec::kPeriodUs};
}

/// In identifier (= priority) order.
inline constexpr std::array<ScheduledFrame, 5> kBusSchedule{
    scheduled<EStopArmCodec>(),    scheduled<ThrusterCmdCodec>(),      scheduled<NavStateCodec>(),
    scheduled<EscFeedbackCodec>(), scheduled<ControllerStatusCodec>(),
};

}  // namespace auv::protocol
