// RxChannelBase.hpp — the type-erased face of an RxChannel, so one RxDispatcher can route frames of
// different message types by identifier. Virtual calls only; no RTTI, no heap.
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/RxCounters.hpp"
#include "protocol/RxResult.hpp"

namespace auv::protocol {

class RxChannelBase {
 public:
  RxChannelBase() = default;
  RxChannelBase(const RxChannelBase&) = delete;
  RxChannelBase& operator=(const RxChannelBase&) = delete;
  virtual ~RxChannelBase() = default;

  /// The 11-bit identifier this channel accepts.
  [[nodiscard]] virtual std::uint32_t id() const = 0;
  /// Validate one frame received at `now_ns` (monotonic clock [ns]) and keep it if valid. O(len).
  virtual RxResult onFrame(const hal::CanFrame& frame, std::uint64_t now_ns) = 0;
  [[nodiscard]] virtual const RxCounters& counters() const = 0;
};

}  // namespace auv::protocol
