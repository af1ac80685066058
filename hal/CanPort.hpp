// CanPort.hpp — the HAL's CAN interface (docs/protocol.md §1), shaped after ArduPilot's AP_HAL::CANIface:
// non-blocking send/receive that never retry or wait inside the tick. Backends: hal/linux (SocketCAN),
// hal/inproc (in-process bus for offline runs). The choice is made when linking/composing, not by #ifdef.
#pragma once

#include <cstdint>
#include <span>

#include "hal/CanFilter.hpp"
#include "hal/CanFrame.hpp"

namespace auv::hal {

enum class IoResult : std::int8_t {
  kOk = 1,          //!< one frame sent / received
  kWouldBlock = 0,  //!< nothing to read, or the TX queue is full (frame dropped and counted)
  kError = -1,      //!< the port is down or broken; see status()
};

struct CanPortStatus {
  bool link_up = false;
  bool bus_off = false;
  bool error_passive = false;
  std::uint32_t tx_dropped = 0U;    //!< frames not sent because the queue was full
  std::uint32_t rx_overflows = 0U;  //!< controller/queue overflows reported by the backend
  std::uint32_t error_frames = 0U;  //!< error frames seen
  std::uint32_t reconnects = 0U;    //!< successful re-opens after the link went away
};

/// Outcome of CanPort::waitReadable.
enum class WaitResult : std::int8_t {
  kReadable = 1,     //!< a frame (or an error the next receive() reports) is pending
  kTimeout = 0,      //!< nothing arrived within the timeout (or a signal ended the wait early)
  kCannotWait = -1,  //!< the port has nothing to wait on (closed/not active): returned at once
};

/// Life cycle (after ArduPilot's CANIface and the ros2_control hardware lifecycle):
///   configure(filters) → activate() → { receive/send in the tick; service(now) off the tight path;
///   waitReadable(timeout) only where blocking is the pacing (lock-step) } .
/// The destructor is protected and non-virtual: a port is owned by value (or by its concrete type) by whoever
/// composes the node and is never deleted through this interface; a public virtual destructor would put an
/// operator delete reference into every backend's vtable (the bare-metal image has no heap). Backends are
/// `final`.
class CanPort {
 public:
  CanPort() = default;
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;

  /// Acceptance filters (copied; empty = every data frame). Call before activate(); on an active port they
  /// take effect at the next (re)open. False when the backend cannot hold that many. Not real-time.
  [[nodiscard]] virtual bool configure(std::span<const CanIdFilter> filters) = 0;
  /// Bring the port up (open, bind). Not real-time. False when it is not up yet: that is not final, service()
  /// keeps trying (the backend's own diagnostics say why).
  [[nodiscard]] virtual bool activate() = 0;
  /// Queue one frame for transmission. Never blocks. O(1).
  [[nodiscard]] virtual IoResult send(const CanFrame& frame) = 0;
  /// Take one received frame if any. Never blocks. O(1).
  [[nodiscard]] virtual IoResult receive(CanFrame& frame) = 0;
  [[nodiscard]] virtual CanPortStatus status() const = 0;
  /// Block until a frame may be readable or timeout_ns [ns] has passed. For lock-step pacing and tests;
  /// never called on the free-running tight path.
  [[nodiscard]] virtual WaitResult waitReadable(std::uint64_t timeout_ns) = 0;
  /// Housekeeping at monotonic time now_ns [ns], once per iteration after the tick's writes: link
  /// supervision and reconnect, rate-limited inside. Never blocks. Returns status().link_up afterwards.
  virtual bool service(std::uint64_t now_ns) = 0;

 protected:
  ~CanPort() = default;  // not virtual, not public: see the class comment
};

/// Transmit outcomes a sender keeps (never retried inside the tick: a full queue is a counted drop).
struct TxCounters {
  std::uint32_t would_block = 0U;  //!< frames the port could not queue
  std::uint32_t errors = 0U;       //!< sends refused because the port was down/broken
};

/// Send one frame and count what became of it. O(1), never blocks.
inline IoResult sendCounted(CanPort& port, const CanFrame& frame, TxCounters& counters) {
  const IoResult r = port.send(frame);
  if (r == IoResult::kWouldBlock) {
    ++counters.would_block;
  } else if (r == IoResult::kError) {
    ++counters.errors;
  }
  return r;
}

}  // namespace auv::hal
