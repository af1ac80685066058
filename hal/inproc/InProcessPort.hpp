// InProcessPort.hpp — one endpoint of an InProcessBus, seen by firmware and simulator as a plain
// hal::CanPort. The offline closed-loop runner wires controller and plant through these instead of
// SocketCAN, with the same frames and codec, so an offline run and a vcan HIL run see the same bits.
// Not thread-safe (see InProcessBus).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/CanPort.hpp"
#include "hal/inproc/FrameRing.hpp"

namespace auv::hal {

inline constexpr std::size_t kInProcessRxDepth = 32U;  //!< receive queue per port [frames]

class InProcessBus;

class InProcessPort final : public CanPort {
 public:
  InProcessPort() = default;
  ~InProcessPort();  // detaches from its bus

  /// Acceptance filters applied on delivery (like CAN_RAW_FILTER); empty = every frame. False (and the
  /// filters unchanged) when there are more than kMaxFilters. Set-up call, before traffic.
  [[nodiscard]] bool configure(std::span<const CanIdFilter> filters) override;
  /// Up when attached to a bus with the link up (nothing to open).
  [[nodiscard]] bool activate() override { return status().link_up; }

  /// Put a frame on the bus: delivered to every other attached port (and to this one if
  /// setReceiveOwn(true)) or to none. kWouldBlock + tx_dropped when a receiver's queue is full;
  /// kError when not attached, link down, or the frame is malformed (len/fd/id). O(ports).
  [[nodiscard]] IoResult send(const CanFrame& frame) override;
  /// Oldest queued frame, stamped with the bus time of its delivery. kError when link down. O(1).
  [[nodiscard]] IoResult receive(CanFrame& frame) override;
  [[nodiscard]] CanPortStatus status() const override;
  /// BusThreading::kShared: block until a frame is queued for this port or timeout_ns [ns] passed.
  /// kSingle: answers at once (no other thread can deliver). kCannotWait when not attached or link down.
  [[nodiscard]] WaitResult waitReadable(std::uint64_t timeout_ns) override;
  /// Nothing to supervise: returns status().link_up.
  bool service(std::uint64_t /*now_ns*/) override { return status().link_up; }

  static constexpr std::size_t kMaxFilters = 16U;

  /// Deliver this port's own frames back to it (SocketCAN CAN_RAW_RECV_OWN_MSGS; off by default).
  void setReceiveOwn(bool on) { receive_own_ = on; }
  /// Fault injection: a port whose link is down neither sends, receives nor gets frames delivered.
  void setLinkUp(bool up) { link_up_ = up; }
  [[nodiscard]] std::size_t pending() const;
  [[nodiscard]] bool attached() const { return bus_ != nullptr; }

 private:
  friend class InProcessBus;
  [[nodiscard]] bool accepting(const CanFrame& frame) const;

  InProcessBus* bus_ = nullptr;
  FrameRing<kInProcessRxDepth> rx_;
  std::uint32_t tx_dropped_ = 0U;
  bool receive_own_ = false;
  std::array<CanIdFilter, kMaxFilters> filters_{};
  std::size_t filter_count_ = 0U;
  bool link_up_ = true;
};

}  // namespace auv::hal
