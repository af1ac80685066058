// ControllerNode.cpp — see ControllerNode.hpp.
#include "app/ControllerNode.hpp"

namespace auv::app {

const core::CoreOutput* ControllerNode::service(std::uint64_t now_ns) {
  hal::CanFrame frame{};
  for (int i = 0; i < kMaxFramesPerService; ++i) {
    if (port_->receive(frame) != hal::IoResult::kOk) {
      break;
    }
    if (frame.id == protocol::NavStateCodec::kId && !frame.extended) {
      static_cast<void>(nav_rx_.onFrame(frame, now_ns));
    } else {
      ++stats_.rx_unknown_id;
    }
  }

  protocol::NavStateMsg nav{};
  const protocol::Freshness fresh = nav_rx_.latest(now_ns, nav);
  if (fresh != protocol::Freshness::kFresh) {
    ++stats_.standby_ticks;
    sendCommands(core::ThrusterVector::Zero(), last_tick_, protocol::ThrusterReadiness::kStandby);
    return nullptr;
  }
  if (have_tick_ && nav.tick == last_tick_) {
    return nullptr;  // lock-step: this sample was already answered
  }
  have_tick_ = true;
  last_tick_ = nav.tick;

  core::Measurement m;
  m.eta = nav.eta;
  m.nu = nav.nu;
  const core::CoreOutput& out = law_->step(m, nav.tick);
  ++stats_.steps;
  sendCommands(out.allocation.command, nav.tick,
               out.safe_state ? protocol::ThrusterReadiness::kStandby : protocol::ThrusterReadiness::kEngaged);
  return &out;
}

void ControllerNode::sendCommands(const core::ThrusterVector& command, std::uint32_t nav_tick,
                                  protocol::ThrusterReadiness readiness) {
  protocol::ThrusterCmdMsg msg;
  msg.command = command;
  msg.nav_tick = nav_tick;
  msg.readiness = readiness;
  hal::CanFrame frame{};
  if (protocol::ThrusterCmdCodec::encode(msg, cmd_counter_.next(), frame) == protocol::EncodeStatus::kNonFinite) {
    return;  // cannot happen: the law never returns non-finite commands; nothing is sent rather than garbage
  }
  static_cast<void>(hal::sendCounted(*port_, frame, stats_.tx));
}

}  // namespace auv::app
