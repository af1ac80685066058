// Replay.cpp — see Replay.hpp.
#include "firmware/targets/m7/replay/Replay.hpp"

#include "core/Kinematics.hpp"
#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/ThrusterCmdCodec.hpp"

namespace auv::m7 {
namespace {

/// NPS AUV II diagonal inertia, rigid body + added mass (firmware/core/reference/ReferenceParams.hpp,
/// column M_ii) [kg, kg, kg, kg m², kg m², kg m²].
core::Vector6 plantInertia() {
  return (core::Vector6() << 6023.0, 9640.0, 23755.0, 4181.0, 50022.0, 20874.0).finished();
}
constexpr double kPlantDampingTimeConstantS = 10.0;  //!< D = M / 10 s (ours) [s]

std::uint32_t elapsed(CycleCounter counter, std::uint32_t start) {
  return counter != nullptr ? counter() - start : 0U;
}

void account(std::uint32_t cost, std::uint32_t& n, std::uint64_t& total, std::uint32_t& worst) {
  ++n;
  total += cost;
  if (cost > worst) {
    worst = cost;
  }
}

std::int16_t wireCommand(const hal::CanFrame& frame, int i) {
  const std::size_t at = protocol::ThrusterCmdCodec::kFirstCommandByte + 2U * static_cast<std::size_t>(i);
  const auto lo = static_cast<std::uint16_t>(frame.data[at]);
  const auto hi = static_cast<std::uint16_t>(frame.data[at + 1U]);
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | static_cast<std::uint16_t>(hi << 8U)));
}

}  // namespace

const core::CoreOutput& ReplayCoreLaw::step(const core::Measurement& measurement, std::uint64_t tick) {
  const std::uint32_t start = counter_ != nullptr ? counter_() : 0U;
  const core::CoreOutput& out = core_.step(measurement, tick);
  if (counter_ != nullptr) {
    account(elapsed(counter_, start), timing_.law_steps, timing_.law_total, timing_.law_max);
  }
  return out;
}

bool ReplayCoreLaw::reset(const core::Vector6& eta) {
  const std::uint32_t start = counter_ != nullptr ? counter_() : 0U;
  const bool ok = core_.init(params_, eta);
  core_.setDisabledThrusters(faulted_);
  if (counter_ != nullptr) {
    std::uint64_t unused_total = 0U;
    account(elapsed(counter_, start), timing_.resets, unused_total, timing_.reset_max);
  }
  return ok;
}

bool ReplayPort::push(const hal::CanFrame& frame) {
  if (rx_count_ >= kRxCapacity) {
    ++dropped_;
    return false;
  }
  rx_[(rx_head_ + rx_count_) % kRxCapacity] = frame;
  ++rx_count_;
  return true;
}

hal::IoResult ReplayPort::send(const hal::CanFrame& frame) {
  if (frame.id == protocol::ThrusterCmdCodec::kId) {
    cmd_ = frame;
    have_cmd_ = true;
  } else {
    ++status_frames_;
  }
  return hal::IoResult::kOk;
}

hal::IoResult ReplayPort::receive(hal::CanFrame& frame) {
  if (rx_count_ == 0U) {
    return hal::IoResult::kWouldBlock;
  }
  frame = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1U) % kRxCapacity;
  --rx_count_;
  return hal::IoResult::kOk;
}

hal::CanPortStatus ReplayPort::status() const {
  hal::CanPortStatus s;
  s.link_up = true;
  s.tx_dropped = dropped_;
  return s;
}

bool ReplayPort::takeCommand(hal::CanFrame& frame) {
  if (!have_cmd_) {
    return false;
  }
  frame = cmd_;
  have_cmd_ = false;
  return true;
}

void FixedPlant::step(const core::Vector6& tau_body, double dt_s) {
  const core::Vector6 m = plantInertia();
  const core::Vector6 nu_dot = (tau_body - m.cwiseProduct(nu) / kPlantDampingTimeConstantS).cwiseQuotient(m);
  const core::Vector6 eta_dot = core::jacobian(eta) * nu;
  eta += dt_s * eta_dot;
  nu += dt_s * nu_dot;
}

ReplayResult runReplay(app::ControlLaw& law, const core::ThrusterLayout& layout,
                       const app::ControllerNodeConfig& node_config, CycleCounter node_counter, RowSink sink,
                       void* context) {
  ReplayResult result;
  ReplayPort port;
  app::ControllerNode node(port, law, node_config);
  FixedPlant plant;
  const core::EffectivenessMatrix b = core::buildEffectiveness(layout);
  protocol::AliveCounter nav_counter;
  protocol::AliveCounter op_counter;
  protocol::AliveCounter esc_counter;
  core::ThrusterVector thrust = core::ThrusterVector::Zero();       // what the thrusters produce [N]
  const double dt_s = static_cast<double>(kReplayPeriodNs) * 1e-9;  // [s]
  bool every_step_answered = true;
  app::LoopTiming timing;
  int rows = 0;
  for (int k = 0; k < kReplaySteps; ++k) {
    const auto tick = static_cast<std::uint32_t>(k);
    const std::uint64_t now_ns = static_cast<std::uint64_t>(k) * kReplayPeriodNs;
    hal::CanFrame frame{};
    protocol::NavStateMsg nav;
    nav.eta = plant.eta;
    nav.nu = plant.nu;
    nav.tick = tick;
    if (protocol::NavStateCodec::encode(nav, nav_counter.next(), frame) == protocol::EncodeStatus::kOk) {
      frame.timestamp_ns = now_ns;
      static_cast<void>(port.push(frame));
    }
    if (tick == 0U || tick == kReplayArmStep) {
      protocol::EStopArmMsg op;
      op.command = tick == 0U ? protocol::OperatorCommand::kDisarm : protocol::OperatorCommand::kArm;
      if (protocol::EStopArmCodec::encode(op, op_counter.next(), frame) == protocol::EncodeStatus::kOk) {
        frame.timestamp_ns = now_ns;
        static_cast<void>(port.push(frame));
      }
    }
    const bool esc_failed = tick >= kReplayEscFaultStep;
    if (tick % kReplayEscEvery == 0U) {
      protocol::EscFeedbackMsg esc;
      esc.thrust_N = thrust;
      esc.fault_mask = esc_failed ? kReplayEscFaultMask : std::uint8_t{0U};
      if (protocol::EscFeedbackCodec::encode(esc, esc_counter.next(), frame) == protocol::EncodeStatus::kOk) {
        frame.timestamp_ns = now_ns;
        static_cast<void>(port.push(frame));
      }
    }

    const std::uint32_t start = node_counter != nullptr ? node_counter() : 0U;
    const app::NodeTelemetry& tel = node.tick(now_ns, timing);
    const std::uint32_t cost = elapsed(node_counter, start);
    timing.last_iteration_done_ns = now_ns;
    const bool armed = tel.state == app::SupervisorState::kArmed;
    if (armed) {
      ++result.armed_steps;
      if (node_counter != nullptr) {
        account(cost, result.node_timing.node_ticks, result.node_timing.node_total,
                result.node_timing.node_max);
      }
    }

    core::Vector6 tau = core::Vector6::Zero();
    hal::CanFrame cmd_frame{};
    protocol::ThrusterCmdMsg cmd;
    const bool got = port.takeCommand(cmd_frame) &&
                     protocol::ThrusterCmdCodec::decode(cmd_frame, cmd) == protocol::DecodeStatus::kOk;
    every_step_answered = every_step_answered && got && cmd.nav_tick == tick;
    thrust.setZero();
    if (got && cmd.readiness == protocol::ThrusterReadiness::kEngaged) {
      for (int i = 0; i < layout.count; ++i) {
        const bool dead = esc_failed && ((kReplayEscFaultMask >> static_cast<unsigned>(i)) & 1U) != 0U;
        thrust(i) =
            dead ? 0.0 : core::commandToThrust(layout.thrusters[static_cast<std::size_t>(i)], cmd.command(i));
      }
      tau = b * thrust;
    }
    plant.step(tau, dt_s);

    if ((k + 1) % kReplayRecordEvery == 0) {
      ReplayRow r;
      r.step = tick;
      r.state = static_cast<std::uint8_t>(tel.state);
      r.readiness = got ? static_cast<std::uint8_t>(cmd.readiness) : 0xFFU;
      for (int i = 0; i < core::kMaxThrusters; ++i) {
        const auto idx = static_cast<std::size_t>(i);
        r.wire[idx] = got ? wireCommand(cmd_frame, i) : std::int16_t{0};
        r.command[idx] = tel.command(i);
      }
      r.w_norm = tel.output.control.w_norm;
      r.v_norm = tel.output.control.v_norm;
      for (int i = 0; i < core::kDof; ++i) {
        r.eta[static_cast<std::size_t>(i)] = plant.eta(i);
      }
      ++rows;
      if (sink != nullptr) {
        sink(r, context);
      }
    }
  }
  result.status_frames = port.statusFrames();
  result.ok = every_step_answered && result.armed_steps > 0U && rows == kReplayRows;
  return result;
}

namespace {
struct TableFill {
  ReplayTable* table;
  std::size_t next;
};
void fillRow(const ReplayRow& row, void* context) {
  auto* fill = static_cast<TableFill*>(context);
  if (fill->next < fill->table->size()) {
    (*fill->table)[fill->next++] = row;
  }
}
}  // namespace

ReplayResult runReplay(app::ControlLaw& law, const core::ThrusterLayout& layout,
                       const app::ControllerNodeConfig& node_config, ReplayTable& out) {
  TableFill fill{&out, 0U};
  return runReplay(law, layout, node_config, nullptr, &fillRow, &fill);
}

}  // namespace auv::m7
