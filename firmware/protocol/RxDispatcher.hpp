// RxDispatcher.hpp — a node's receive routing table: every frame a node listens to is registered here once,
// at construction, and everything else follows from that table:
//  - routing: drain()/dispatch() hand each frame to the RxChannel registered for its identifier (validation,
//    counters, freshness) and then call the node's handler for that channel with the outcome;
//  - counting: frames nobody listens to (unknown 11-bit IDs, every extended-ID frame) are counted here, and
//    total() sums them with every channel's counters (the ControllerStatus receive summary, the run
//    summaries);
//  - filtering: filters() lists the identifiers as acceptance filters, which auv_fw and auv_sim install in
//    the kernel (SocketCAN) — no filter list is written by hand.
// A route may also be observe-only (observe()): the frame is not validated, only handed to the handler (the
// simulator notes that a controller is on the bus from its ControllerStatus frames).
// Adding a frame to a node: its codec, its DBC entry, an RxChannel member and one attach() line.
// Channels and owners are caller-owned (pointers, no heap). dispatch() is O(kMaxRoutes + len).
// Not thread-safe: one loop thread owns it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/CanFilter.hpp"
#include "hal/CanFrame.hpp"
#include "hal/CanPort.hpp"
#include "protocol/RxChannelBase.hpp"
#include "protocol/RxCounters.hpp"
#include "protocol/RxResult.hpp"

namespace auv::protocol {

template <std::size_t kMaxRoutes>
class RxDispatcher {
 public:
  /// What a node does after its channel judged a frame: called for every frame routed to the channel
  /// (accepted or rejected) with the channel's verdict and the receive time [ns].
  using Handler = void (*)(void* owner, RxResult result, std::uint64_t now_ns);

  /// Register a channel without a handler (its counters and latest() are all the owner needs).
  /// False if the table is full or the identifier is already taken. O(kMaxRoutes).
  [[nodiscard]] bool attach(RxChannelBase& channel) { return add(&channel, channel.id(), nullptr, nullptr); }

  /// Register a channel whose outcome goes to `(owner.*kMember)(RxResult, now_ns)`. O(kMaxRoutes).
  template <auto kMember, class Owner>
  [[nodiscard]] bool attach(RxChannelBase& channel, Owner& owner) {
    return add(&channel, channel.id(), &call<kMember, Owner>, &owner);
  }

  /// Route 11-bit identifier `id` to `(owner.*kMember)(RxResult::kAccepted, now_ns)` without validation.
  /// Observed frames are not part of total(). O(kMaxRoutes).
  template <auto kMember, class Owner>
  [[nodiscard]] bool observe(std::uint32_t id, Owner& owner) {
    return add(nullptr, id, &call<kMember, Owner>, &owner);
  }

  /// Offer one frame received at `now_ns` [ns]. O(kMaxRoutes + len).
  RxResult dispatch(const hal::CanFrame& frame, std::uint64_t now_ns) {
    const Route* r = frame.extended ? nullptr : find(frame.id);
    if (r == nullptr) {
      saturatingIncrement(own_.unknown_id);
      return RxResult::kUnknownId;
    }
    const RxResult result = r->channel != nullptr ? r->channel->onFrame(frame, now_ns) : RxResult::kAccepted;
    if (r->handler != nullptr) {
      r->handler(r->owner, result, now_ns);
    }
    return result;
  }

  /// Read and dispatch up to `max_frames` frames from `port`, stopping at the first empty read. Returns
  /// the number of frames read (== max_frames: the bound was hit and frames may be left). O(max_frames).
  int drain(hal::CanPort& port, std::uint64_t now_ns, int max_frames) {
    hal::CanFrame frame{};
    int read = 0;
    for (; read < max_frames; ++read) {
      if (port.receive(frame) != hal::IoResult::kOk) {
        break;
      }
      static_cast<void>(dispatch(frame, now_ns));
    }
    return read;
  }

  /// Frames for which no route was registered.
  [[nodiscard]] std::uint32_t unknownIds() const { return own_.unknown_id; }

  /// Saturating sum of every channel's counters plus the dispatcher's unknown-ID count. O(kMaxRoutes).
  [[nodiscard]] RxCounters total() const {
    RxCounters t = own_;
    for (std::size_t i = 0U; i < count_; ++i) {
      if (routes_[i].channel != nullptr) {
        t += routes_[i].channel->counters();
      }
    }
    return t;
  }

  /// The routed identifiers as exact-match acceptance filters, in registration order. Writes at most
  /// out.size() entries and returns the number of routes (> out.size(): `out` was too small). O(kMaxRoutes).
  std::size_t filters(std::span<hal::CanIdFilter> out) const {
    for (std::size_t i = 0U; i < count_ && i < out.size(); ++i) {
      out[i] = hal::CanIdFilter{routes_[i].id, hal::kStandardIdMask, false};
    }
    return count_;
  }

  /// The filter list as a fixed array (entries ≥ routeCount() are unused). O(kMaxRoutes).
  [[nodiscard]] std::array<hal::CanIdFilter, kMaxRoutes> filterArray() const {
    std::array<hal::CanIdFilter, kMaxRoutes> a{};
    static_cast<void>(filters(a));
    return a;
  }

  [[nodiscard]] std::size_t routeCount() const { return count_; }

 private:
  struct Route {
    RxChannelBase* channel = nullptr;  //!< null for an observe-only route
    std::uint32_t id = 0U;
    Handler handler = nullptr;
    void* owner = nullptr;
  };

  template <auto kMember, class Owner>
  static void call(void* owner, RxResult result, std::uint64_t now_ns) {
    (static_cast<Owner*>(owner)->*kMember)(result, now_ns);
  }

  bool add(RxChannelBase* channel, std::uint32_t id, Handler handler, void* owner) {
    if (count_ >= kMaxRoutes || id > hal::kStandardIdMask || find(id) != nullptr) {
      return false;
    }
    routes_[count_] = Route{channel, id, handler, owner};
    ++count_;
    return true;
  }

  [[nodiscard]] const Route* find(std::uint32_t id) const {
    for (std::size_t i = 0U; i < count_; ++i) {
      if (routes_[i].id == id) {
        return &routes_[i];
      }
    }
    return nullptr;
  }

  std::array<Route, kMaxRoutes> routes_{};
  std::size_t count_ = 0U;
  RxCounters own_{};
};

}  // namespace auv::protocol
