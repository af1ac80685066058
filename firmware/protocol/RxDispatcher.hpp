// RxDispatcher.hpp — routes each received frame to the RxChannel registered for its identifier and counts
// frames nobody listens to (unknown 11-bit IDs and every extended-ID frame). Channels are attached once
// at start-up (pointers to caller-owned objects, no heap). dispatch() is O(kMaxChannels + len).
// Not thread-safe: one loop thread owns it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/RxChannelBase.hpp"
#include "protocol/RxCounters.hpp"
#include "protocol/RxResult.hpp"

namespace auv::protocol {

template <std::size_t kMaxChannels>
class RxDispatcher {
 public:
  /// Register a channel. False if full or if its identifier is already taken. O(kMaxChannels).
  [[nodiscard]] bool attach(RxChannelBase& channel) {
    if (count_ >= kMaxChannels || find(channel.id()) != nullptr) {
      return false;
    }
    channels_[count_] = &channel;
    ++count_;
    return true;
  }

  /// Offer one frame received at `now_ns` [ns]. O(kMaxChannels + len).
  RxResult dispatch(const hal::CanFrame& frame, std::uint64_t now_ns) {
    RxChannelBase* ch = frame.extended ? nullptr : find(frame.id);
    if (ch == nullptr) {
      saturatingIncrement(own_.unknown_id);
      return RxResult::kUnknownId;
    }
    return ch->onFrame(frame, now_ns);
  }

  /// Frames for which no channel was registered.
  [[nodiscard]] std::uint32_t unknownIds() const { return own_.unknown_id; }

  /// Saturating sum of every channel's counters plus the dispatcher's unknown-ID count. O(kMaxChannels).
  [[nodiscard]] RxCounters total() const {
    RxCounters t = own_;
    for (std::size_t i = 0U; i < count_; ++i) {
      t += channels_[i]->counters();
    }
    return t;
  }

 private:
  RxChannelBase* find(std::uint32_t id) const {
    for (std::size_t i = 0U; i < count_; ++i) {
      if (channels_[i]->id() == id) {
        return channels_[i];
      }
    }
    return nullptr;
  }

  std::array<RxChannelBase*, kMaxChannels> channels_{};
  std::size_t count_ = 0U;
  RxCounters own_{};
};

}  // namespace auv::protocol
