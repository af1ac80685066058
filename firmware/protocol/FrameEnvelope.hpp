// FrameEnvelope.hpp — the checks and set-up shared by every codec: identifier, exact length, E2E CRC.
// Kept apart from the per-frame codecs so each of them only lays out its own signals.
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/E2eProtection.hpp"

namespace auv::protocol {

/// Reset `f` to an all-zero frame with the given identity (reserved bytes are sent as 0). O(1).
constexpr void startFrame(hal::CanFrame& f, std::uint32_t id, std::uint8_t len, bool fd) {
  f = hal::CanFrame{};
  f.id = id;
  f.len = len;
  f.fd = fd;
}

/// Identifier, length and CRC checks in that order. The FD flag is not checked: a classic-length
/// frame is valid in either format, and a length above 8 cannot be classic. O(len).
[[nodiscard]] constexpr DecodeStatus checkEnvelope(const hal::CanFrame& f, std::uint32_t id,
                                                   std::uint8_t len) {
  if (f.extended || f.id != id) {
    return DecodeStatus::kWrongId;
  }
  if (f.len != len) {
    return DecodeStatus::kBadLength;
  }
  if (!e2eCrcValid(f)) {
    return DecodeStatus::kBadCrc;
  }
  return DecodeStatus::kOk;
}

}  // namespace auv::protocol
