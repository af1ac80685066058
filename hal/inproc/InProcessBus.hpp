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
//  - a port with acceptance filters (CanPort::configure) gets only the frames they accept, like a CAN_RAW
//    socket with CAN_RAW_FILTER; a port without filters gets every frame.
// Threading: BusThreading::kSingle (default) — one thread (the offline runner) drives all ports, no locks, no
// OS; BusThreading::kShared — ports are used from different threads (the real FirmwareLoop in its thread
// against the simulator in another): every send/receive takes the bus's mutex and a send wakes the
// receivers blocked in waitReadable(). attach()/detach() are set-up calls in both modes (before the threads
// start). State: O(kInProcessMaxPorts) pointers; send O(ports · filters), receive O(1).
#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include "hal/CanFrame.hpp"
#include "hal/CanPort.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::hal {

inline constexpr std::size_t kInProcessMaxPorts = 8U;

enum class BusThreading : std::uint8_t {
  kSingle,  //!< one thread drives every port (offline runner, unit tests): no locking
  kShared,  //!< ports live in different threads: a mutex per bus, senders wake waiting receivers
};

class InProcessBus {
 public:
  explicit InProcessBus(BusThreading threading = BusThreading::kSingle) : threading_(threading) {}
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
  [[nodiscard]] BusThreading threading() const { return threading_; }

 private:
  friend class InProcessPort;
  [[nodiscard]] IoResult transmit(InProcessPort& from, const CanFrame& frame);
  [[nodiscard]] IoResult transmitLocked(InProcessPort& from, const CanFrame& frame);
  [[nodiscard]] IoResult take(InProcessPort& port, CanFrame& frame);
  [[nodiscard]] std::size_t pendingOf(const InProcessPort& port);
  [[nodiscard]] WaitResult waitFor(InProcessPort& port, std::uint64_t timeout_ns);

  BusThreading threading_;
  std::mutex mutex_;                //!< kShared only: guards every ring and counter below
  std::condition_variable frames_;  //!< kShared only: notified after each delivery

  std::array<InProcessPort*, kInProcessMaxPorts> ports_{};
  std::size_t count_ = 0U;
  std::uint64_t now_ns_ = 0U;
  std::uint64_t frames_sent_ = 0U;
};

}  // namespace auv::hal
