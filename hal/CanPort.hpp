// CanPort.hpp — the HAL's CAN interface (docs/protocol.md §1), shaped after ArduPilot's AP_HAL::CANIface:
// non-blocking send/receive that never retry or wait inside the tick. Backends: hal/linux (SocketCAN),
// hal/inproc (in-process bus for offline runs). The choice is made when linking/composing, not by #ifdef.
#pragma once

#include <cstdint>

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

class CanPort {
 public:
  CanPort() = default;
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;
  virtual ~CanPort() = default;

  /// Queue one frame for transmission. Never blocks. O(1).
  [[nodiscard]] virtual IoResult send(const CanFrame& frame) = 0;
  /// Take one received frame if any. Never blocks. O(1).
  [[nodiscard]] virtual IoResult receive(CanFrame& frame) = 0;
  [[nodiscard]] virtual CanPortStatus status() const = 0;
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
