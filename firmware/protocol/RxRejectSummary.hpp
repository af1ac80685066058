// RxRejectSummary.hpp — the 16-bit, saturated copy of RxCounters' reject fields that fits in the
// ControllerStatus frame (accepted frames are not reported: they are implied by the rates).
#pragma once

#include <cstdint>

#include "protocol/RxCounters.hpp"

namespace auv::protocol {

struct RxRejectSummary {
  std::uint16_t bad_length = 0U;
  std::uint16_t bad_crc = 0U;
  std::uint16_t counter_jump = 0U;
  std::uint16_t stale = 0U;
  std::uint16_t out_of_range = 0U;
  std::uint16_t unknown_id = 0U;
};

/// Each field min(count, 65535). O(1).
[[nodiscard]] constexpr RxRejectSummary summarize(const RxCounters& c) {
  constexpr std::uint32_t kMax = 0xFFFFU;
  auto sat = [](std::uint32_t v) { return static_cast<std::uint16_t>(v > kMax ? kMax : v); };
  RxRejectSummary s{};
  s.bad_length = sat(c.bad_length);
  s.bad_crc = sat(c.bad_crc);
  s.counter_jump = sat(c.counter_jump);
  s.stale = sat(c.stale);
  s.out_of_range = sat(c.out_of_range);
  s.unknown_id = sat(c.unknown_id);
  return s;
}

}  // namespace auv::protocol
