// BusWaiter.hpp — how SimLoop waits for the controller's frames without knowing the CAN backend: auv_sim
// implements it over SocketCanPort (poll(2) on the socket, link supervision), the tests over the in-process
// bus with a controller node that runs inside the wait. Not on a real-time path of the firmware.
#pragma once

#include <cstdint>

namespace auv::sim {

class BusWaiter {
 public:
  BusWaiter() = default;
  BusWaiter(const BusWaiter&) = delete;
  BusWaiter& operator=(const BusWaiter&) = delete;
  virtual ~BusWaiter() = default;

  /// Block until a frame may be readable or timeout_ns has passed (a signal may end it early).
  /// Returns true when something is pending.
  virtual bool waitReadable(std::uint64_t timeout_ns) = 0;
  /// Housekeeping between ticks at monotonic time now_ns (e.g. SocketCAN link supervision). Never blocks.
  virtual void service(std::uint64_t now_ns) = 0;
};

}  // namespace auv::sim
