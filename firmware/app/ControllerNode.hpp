// ControllerNode.hpp — the controller side of one tick on the bus: receive → validate/decode NavState →
// control law → encode ThrusterCmd → send (STYLE: data flows one way). OS-free: the port, the time and
// the law are passed in, so the same code runs in the offline runner (in-process bus), in auv_fw (SocketCAN)
// and in tests.
//
// Lock-step rule: one law step per NEW navigation sample (its tick differs from the last one used). Stale
// or missing navigation → commands are zero and Readiness = Standby (ESCs output nothing).
#pragma once

#include <cstdint>

#include "app/ControlLaw.hpp"
#include "hal/CanPort.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/ThrusterCmdCodec.hpp"

namespace auv::app {

struct ControllerNodeStats {
  std::uint64_t steps = 0U;            //!< law steps taken
  std::uint64_t standby_ticks = 0U;    //!< service() calls that sent zero commands (no fresh navigation)
  hal::TxCounters tx{};                //!< ThrusterCmd sends that were dropped (queue full) or refused
  std::uint32_t rx_unknown_id = 0U;    //!< frames on the port that are not NavState
};

class ControllerNode {
 public:
  /// nav_timeout_ns: navigation older than this is stale [ns]. Neither reference may dangle.
  ControllerNode(hal::CanPort& port, ControlLaw& law, std::uint64_t nav_timeout_ns)
      : port_(&port), law_(&law), nav_rx_(nav_timeout_ns) {}

  /// Drain the port (at most kMaxFramesPerService frames), then step the law if a new, fresh navigation
  /// sample arrived and send the commands; otherwise send Standby zeros. Returns the law's output of this
  /// call, or nullptr when the law did not run. O(frames).
  const core::CoreOutput* service(std::uint64_t now_ns);

  [[nodiscard]] const protocol::RxCounters& navCounters() const { return nav_rx_.counters(); }
  [[nodiscard]] const ControllerNodeStats& stats() const { return stats_; }

  static constexpr int kMaxFramesPerService = 64;  //!< bound of the receive loop per tick

 private:
  void sendCommands(const core::ThrusterVector& command, std::uint32_t nav_tick, protocol::ThrusterReadiness r);

  hal::CanPort* port_;
  ControlLaw* law_;
  protocol::RxChannel<protocol::NavStateCodec> nav_rx_;
  protocol::AliveCounter cmd_counter_{};
  bool have_tick_ = false;
  std::uint32_t last_tick_ = 0U;
  ControllerNodeStats stats_{};
};

}  // namespace auv::app
