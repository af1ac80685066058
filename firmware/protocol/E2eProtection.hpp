// E2eProtection.hpp — the end-to-end protection every frame of config/can/auv.dbc carries, modelled on
// AUTOSAR E2E profile 1 (variant "DATAID_BOTH"): a 4-bit alive counter and a CRC-8/SAE-J1850 that also
// covers a 16-bit Data ID, so a frame that arrives under the wrong identifier fails its CRC.
//
// Layout (identical in every frame, E2E P1 default offsets):
//   byte 0        CRC-8/SAE-J1850
//   byte 1 [3:0]  alive counter, 0…15, +1 per transmitted frame, 15 → 0
//   byte 1 [7:4]  reserved, sent as 0
// CRC input, in this order: DataID low byte, DataID high byte, payload bytes 1 … len−1 (every byte of the
// frame except the CRC byte itself, reserved bytes included). DataID = the 11-bit CAN identifier, so
// low byte = id & 0xFF, high byte = id >> 8 (0…7). One CRC pass: init 0xFF, xor-out 0xFF.
// Not claimed bit-compatible with a particular AUTOSAR stack (their start-value chaining differs by
// release); the DBC comments state exactly the computation above.
#pragma once

#include <cstdint>
#include <span>

#include "hal/CanFrame.hpp"
#include "protocol/Crc8J1850.hpp"

namespace auv::protocol {

inline constexpr std::size_t kCrcByte = 0U;
inline constexpr std::size_t kCounterByte = 1U;
inline constexpr std::uint8_t kAliveCounterMask = 0x0FU;
inline constexpr std::uint8_t kAliveCounterModulo = 16U;
inline constexpr std::size_t kE2eHeaderBytes = 2U;  //!< CRC + counter byte; payload fields start here

/// CRC of a frame as defined above. Precondition: 1 ≤ frame.len ≤ kCanFdMaxData. O(len).
[[nodiscard]] constexpr std::uint8_t e2eCrc(const hal::CanFrame& frame) {
  std::uint8_t reg = crc8J1850Init();
  reg = crc8J1850Update(reg, static_cast<std::uint8_t>(frame.id & 0xFFU));
  reg = crc8J1850Update(reg, static_cast<std::uint8_t>((frame.id >> 8U) & 0xFFU));
  if (frame.len > kCounterByte) {
    reg = crc8J1850Update(
        reg, std::span<const std::uint8_t>(frame.data.data() + kCounterByte, frame.len - kCounterByte));
  }
  return crc8J1850Finish(reg);
}

/// Write the alive counter (low 4 bits of `counter`) and then the CRC. Call after every other byte of
/// the payload is final. O(len).
constexpr void e2eProtect(hal::CanFrame& frame, std::uint8_t counter) {
  frame.data[kCounterByte] = static_cast<std::uint8_t>(counter & kAliveCounterMask);
  frame.data[kCrcByte] = e2eCrc(frame);
}

/// True when byte 0 holds the CRC of the rest. Precondition as e2eCrc. O(len).
[[nodiscard]] constexpr bool e2eCrcValid(const hal::CanFrame& frame) {
  return frame.data[kCrcByte] == e2eCrc(frame);
}

/// The alive counter of a frame (0…15). O(1).
[[nodiscard]] constexpr std::uint8_t e2eCounter(const hal::CanFrame& frame) {
  return static_cast<std::uint8_t>(frame.data[kCounterByte] & kAliveCounterMask);
}

}  // namespace auv::protocol
