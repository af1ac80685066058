// SimNode.cpp — see SimNode.hpp.
#include "sim_host/offline/SimNode.hpp"

#include "core/allocation/ThrusterEffectiveness.hpp"
#include "protocol/NavStateCodec.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace auv::sim {

namespace {
using State12 = Eigen::Matrix<double, 12, 1>;
constexpr double kNsPerS = 1e9;
}  // namespace

SimNode::SimNode(const Scenario& scenario, const PlantModel& plant, hal::CanPort& port)
    : plant_(&plant),
      port_(&port),
      dt_s_(scenario.core.controller.dt_s),
      substeps_(scenario.plant_substeps),
      thruster_count_(scenario.core.thrusters.count),
      b_(core::buildEffectiveness(scenario.core.thrusters)),
      current_enabled_(scenario.current_enabled),
      // The ESC keeps the newest command; its own timeout (ThrusterModel) is what zeroes thrust.
      cmd_rx_(static_cast<std::uint64_t>(scenario.command_timeout_s * kNsPerS)),
      eta_(scenario.initial_eta),
      nu_(scenario.initial_nu) {
  bank_.init(scenario.core.thrusters, scenario.thruster_dynamics, scenario.thruster_time_constant_s,
             scenario.command_timeout_s);
  ocean_.init(scenario.current);
  noise_.init(scenario.noise);
  const SensorNoiseParams& n = scenario.noise;
  noise_enabled_ = !(n.eta_sigma.isZero(0.0) && n.eta_bias.isZero(0.0) && n.nu_sigma.isZero(0.0) &&
                     n.nu_bias.isZero(0.0));
}

void SimNode::publish(std::uint64_t tick) {
  const double t = timeOf(tick);
  if (current_enabled_) {
    current_.ned_m_s = ocean_.sample(t);
    current_.mss = ocean_.mss();
  }
  if (noise_enabled_) {
    measurement_ = noise_.apply(eta_, nu_);
  } else {  // bit-identical to apply() with zero σ and bias, without drawing 12 normals per tick
    measurement_.eta = eta_;
    measurement_.nu = nu_;
  }
  protocol::NavStateMsg msg;
  msg.eta = measurement_.eta;
  msg.nu = measurement_.nu;
  msg.tick = static_cast<std::uint32_t>(tick);
  hal::CanFrame frame{};
  if (protocol::NavStateCodec::encode(msg, nav_counter_.next(), frame) == protocol::EncodeStatus::kNonFinite) {
    return;  // a diverged plant publishes nothing; the controller goes stale and stops the thrusters
  }
  static_cast<void>(hal::sendCounted(*port_, frame, stats_.tx));
}

void SimNode::receive(std::uint64_t tick) {
  const double t = timeOf(tick);
  const auto now_ns = static_cast<std::uint64_t>(static_cast<double>(tick) * dt_s_ * kNsPerS);
  hal::CanFrame frame{};
  for (int i = 0; i < kMaxFramesPerReceive; ++i) {
    if (port_->receive(frame) != hal::IoResult::kOk) {
      break;
    }
    if (frame.id != protocol::ThrusterCmdCodec::kId || frame.extended) {
      ++stats_.rx_unknown_id;
      continue;
    }
    if (cmd_rx_.onFrame(frame, now_ns) != protocol::RxResult::kAccepted) {
      continue;
    }
    protocol::ThrusterCmdMsg msg;
    if (cmd_rx_.latest(now_ns, msg) != protocol::Freshness::kFresh) {
      continue;
    }
    if (msg.readiness == protocol::ThrusterReadiness::kEngaged) {
      command_ = msg.command;
      ++stats_.commands_applied;
    } else {
      command_.setZero();
      ++stats_.standby_commands;
    }
    bank_.setCommands(command_, t);
  }
}

void SimNode::advance(std::uint64_t tick) {
  const double h = dt_s_ / static_cast<double>(substeps_);
  double t = timeOf(tick);
  State12 x;
  x << eta_, nu_;
  for (int s = 0; s < substeps_; ++s) {
    bank_.step(t, h);
    tau_ = bank_.wrench(b_);
    const auto f = [this](double /*t*/, const State12& xs) -> State12 {
      const core::Vector6 eta = xs.head<6>();
      const core::Vector6 nu = xs.tail<6>();
      State12 dx;
      dx << plant_->etaDot(eta, nu), plant_->nuDot(eta, nu, tau_, current_);
      return dx;
    };
    x = rk4Step(f, t, x, h);
    t += h;
  }
  eta_ = x.head<6>();
  nu_ = x.tail<6>();
}

}  // namespace auv::sim
