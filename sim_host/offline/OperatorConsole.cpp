// OperatorConsole.cpp — see OperatorConsole.hpp.
#include "sim_host/offline/OperatorConsole.hpp"

#include "protocol/EStopArmCodec.hpp"

namespace auv::sim {

void OperatorConsole::publish(std::uint64_t tick, hal::CanPort& port, hal::TxCounters& tx) {
  if (!enabled_) {
    return;
  }
  protocol::EStopArmMsg msg;
  if (tick == 0U && !disarm_sent_) {
    msg.command = protocol::OperatorCommand::kDisarm;
    disarm_sent_ = true;
  } else if (tick == arm_tick_ && !arm_sent_) {
    msg.command = protocol::OperatorCommand::kArm;
    arm_sent_ = true;
  } else {
    return;
  }
  hal::CanFrame frame{};
  if (protocol::EStopArmCodec::encode(msg, counter_.next(), frame) != protocol::EncodeStatus::kOk) {
    return;  // cannot happen for a valid enum; nothing half-built is sent
  }
  ++frames_sent_;
  static_cast<void>(hal::sendCounted(port, frame, tx));
}

}  // namespace auv::sim
