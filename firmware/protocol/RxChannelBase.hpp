// RxChannelBase.hpp — the type-erased face of an RxChannel, so one RxDispatcher can route frames of
// different message types by identifier. Virtual calls only; no RTTI, no heap.
// The destructor is protected and non-virtual: channels are members of their owner (ControllerNode, the
// simulator), never deleted through a base pointer, and a public virtual destructor would give every
// RxChannel<…> a deleting destructor in its vtable that references operator delete — a heap reference
// the bare-metal image's link fence rejects (docs/m7-image.md). RxChannel is `final`, so
// -Wnon-virtual-dtor stays clean.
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

  /// The 11-bit identifier this channel accepts.
  [[nodiscard]] virtual std::uint32_t id() const = 0;
  /// Validate one frame received at `now_ns` (monotonic clock [ns]) and keep it if valid. O(len).
  virtual RxResult onFrame(const hal::CanFrame& frame, std::uint64_t now_ns) = 0;
  [[nodiscard]] virtual const RxCounters& counters() const = 0;

 protected:
  ~RxChannelBase() = default;  // not virtual, not public: see the file comment
};

}  // namespace auv::protocol
