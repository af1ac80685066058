// InProcessBus.hpp — a CAN bus inside one process for offline closed-loop runs and tests: up to
// kInProcessMaxPorts InProcessPort endpoints, fixed receive rings, no heap, no OS.
// Semantics, modelled on SocketCAN CAN_RAW with local loopback (the vcan HIL setup):
//  - a frame sent on one port is delivered to every OTHER attached port whose link is up, in send order;
//    to the sender itself only with setReceiveOwn(true) (CAN_RAW delivers to other sockets, not to the
//    sending socket, by default);
//  - delivery is all-or-nothing, like a frame on a wire: if any receiver's ring is full the send returns
//    kWouldBlock, the sender's tx_dropped counts it and nobody gets it (so every attached port must be
//    drained each cycle);
//  - delivered frames are stamped with the bus time set by setTimeNs() (the runner's simulated clock);
//  - no arbitration, no bit timing: order is send order.
// NOT thread-safe: one thread (the offline runner) drives all ports. State: O(kInProcessMaxPorts)
// pointers; send O(ports), receive O(1).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/CanFrame.hpp"
#include "hal/CanPort.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::hal {

inline constexpr std::size_t kInProcessMaxPorts = 8U;

class InProcessBus {
 public:
  InProcessBus() = default;
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;
  ~InProcessBus();  // detaches every port

  /// Connect a port (not already on a bus). False when the bus is full or the port is attached. O(ports).
  [[nodiscard]] bool attach(InProcessPort& port);
  /// Disconnect a port; its queued frames are discarded. O(ports).
  void detach(InProcessPort& port);

  /// Simulated time stamped onto delivered frames [ns].
  void setTimeNs(std::uint64_t now_ns) { now_ns_ = now_ns; }
  [[nodiscard]] std::uint64_t timeNs() const { return now_ns_; }
  [[nodiscard]] std::size_t portCount() const { return count_; }
  [[nodiscard]] std::uint64_t framesSent() const { return frames_sent_; }

 private:
  friend class InProcessPort;
  [[nodiscard]] IoResult transmit(InProcessPort& from, const CanFrame& frame);

  std::array<InProcessPort*, kInProcessMaxPorts> ports_{};
  std::size_t count_ = 0U;
  std::uint64_t now_ns_ = 0U;
  std::uint64_t frames_sent_ = 0U;
};

}  // namespace auv::hal
