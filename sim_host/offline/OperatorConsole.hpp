// OperatorConsole.hpp — the simulator standing in for the operator's console (docs/architecture.md §7,
// arming): it sends EStopArm Disarm at tick 0 and Arm at the arm tick, each exactly once, so the firmware
// sees the arm edge (Disarm followed later by Arm) that it requires. Part of the simulator's publish step:
// the frames go out before that tick's NavState, so a lock-step controller reads them together with the
// sample.
#pragma once

#include <cstdint>

#include "hal/CanPort.hpp"
#include "protocol/AliveCounter.hpp"

namespace auv::sim {

class OperatorConsole {
 public:
  /// enabled = false: sends nothing (tests or a real console drive EStopArm themselves).
  OperatorConsole(bool enabled, std::uint64_t arm_tick) : enabled_(enabled), arm_tick_(arm_tick) {}

  /// Sends this tick's EStopArm frame, if any (Disarm at tick 0, Arm at the arm tick). O(1).
  void publish(std::uint64_t tick, hal::CanPort& port, hal::TxCounters& tx);

  [[nodiscard]] bool enabled() const { return enabled_; }
  [[nodiscard]] std::uint64_t armTick() const { return arm_tick_; }
  [[nodiscard]] bool disarmSent() const { return disarm_sent_; }
  [[nodiscard]] bool armSent() const { return arm_sent_; }
  [[nodiscard]] std::uint32_t framesSent() const { return frames_sent_; }

 private:
  bool enabled_;
  std::uint64_t arm_tick_;
  bool disarm_sent_ = false;
  bool arm_sent_ = false;
  std::uint32_t frames_sent_ = 0U;  //!< EStopArm frames handed to the port (accepted or not)
  protocol::AliveCounter counter_{};
};

}  // namespace auv::sim
