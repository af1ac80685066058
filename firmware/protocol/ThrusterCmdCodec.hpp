// ThrusterCmdCodec.hpp — pack/unpack of frame ThrusterCmd (config/can/auv.dbc, BO_ 256): controller →
// ESCs at 1 kHz. CAN FD, 24 bytes. Layout: 0 CRC | 1 counter | 2 Readiness | 3 reserved | 4–7 NavTick u32
// | 8–23 eight int16 LE commands, factor 1/32767 (raw ±32767 ↔ ±1; raw −32768 is out of range).
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/Quantize.hpp"
#include "protocol/ThrusterCmdMsg.hpp"

namespace auv::protocol {

struct ThrusterCmdCodec {
  using Message = ThrusterCmdMsg;
  static constexpr std::uint32_t kId = 0x100U;
  static constexpr std::uint8_t kLength = 24U;
  static constexpr bool kFd = true;
  static constexpr std::uint32_t kPeriodUs = 1'000U;  //!< one per controller tick
  static constexpr std::size_t kReadinessByte = 2U;
  static constexpr std::size_t kNavTickByte = 4U;
  static constexpr std::size_t kFirstCommandByte = 8U;
  static constexpr FixedPoint kCommand{1.0 / 32767.0, 32767.0, -32767, 32767};  //!< normalised [-1, 1]

  /// Pure. Commands are clamped to [-1, 1] (kSaturated); NaN/Inf → kNonFinite, frame untouched. O(len).
  [[nodiscard]] static EncodeStatus encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out);
  /// Pure. `out` is written only on kOk. O(len).
  [[nodiscard]] static DecodeStatus decode(const hal::CanFrame& frame, Message& out);
};

}  // namespace auv::protocol
