// ControllerStatusCodec.hpp — pack/unpack of frame ControllerStatus (config/can/auv.dbc, BO_ 768):
// controller → all at 100 Hz (every 10th tick): the heartbeat. CAN FD, 32 bytes. Layout: 0 CRC | 1 counter
// | 2 State | 3 reserved | 4–7 FaultFlags | 8–11 OverrunCount | 12–15 WorstStepTime [µs] | 16–19 Tick
// | 20–31 six uint16 reject counters: BadLength BadCrc CounterJump Stale OutOfRange UnknownId.
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/ControllerStatusMsg.hpp"

namespace auv::protocol {

struct ControllerStatusCodec {
  using Message = ControllerStatusMsg;
  static constexpr std::uint32_t kId = 0x300U;
  static constexpr std::uint8_t kLength = 32U;
  static constexpr bool kFd = true;
  static constexpr std::uint32_t kPeriodUs = 10'000U;  //!< 100 Hz
  static constexpr std::size_t kStateByte = 2U;
  static constexpr std::size_t kFaultFlagsByte = 4U;
  static constexpr std::size_t kOverrunByte = 8U;
  static constexpr std::size_t kWorstStepByte = 12U;
  static constexpr std::size_t kTickByte = 16U;
  static constexpr std::size_t kRxSummaryByte = 20U;

  /// Pure. kNonFinite (frame untouched) only for a state outside the enum. O(len).
  [[nodiscard]] static EncodeStatus encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out);
  /// Pure. `out` is written only on kOk. O(len).
  [[nodiscard]] static DecodeStatus decode(const hal::CanFrame& frame, Message& out);
};

}  // namespace auv::protocol
