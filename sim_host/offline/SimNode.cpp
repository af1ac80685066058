// SimNode.cpp — see SimNode.hpp.
#include "sim_host/offline/SimNode.hpp"

#include <algorithm>
#include <cmath>

#include "core/allocation/ThrusterEffectiveness.hpp"
#include "protocol/ControllerStatusCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace auv::sim {

namespace {
constexpr double kNsPerS = 1e9;
// What the simulated ESCs report beyond error_count and esc_index: a 4S Li-ion pack at rest (16 V), water
// at 20 °C; current and rpm are not modelled by the thruster models and read 0 (docs/dronecan.md
// §9.4).
constexpr float kEscVoltage_V = 16.0F;
constexpr float kEscTemperature_K = 293.15F;
}  // namespace

SimNode::SimNode(const Scenario& scenario, const PlantModel& plant, hal::CanPort& port)
    : perturbed_(scenario.mismatch.isIdentity()
                     ? nullptr
                     : makePlant(scenario.vehicle, scenario.variant, scenario.mismatch)),
      plant_(perturbed_ ? perturbed_.get() : &plant),
      port_(&port),
      dt_s_(scenario.dt()),
      substeps_(scenario.plant_substeps),
      thruster_count_(scenario.plant_thrusters.layout.count),
      b_(core::buildEffectiveness(scenario.plant_thrusters.layout)),
      current_enabled_(scenario.current_enabled),
      operator_(scenario.operator_enabled, scenario.armTick()),
      // The ESC keeps the newest command; its own timeout (ThrusterModel) is what zeroes thrust.
      cmd_rx_(static_cast<std::uint64_t>(scenario.command_timeout_s * kNsPerS)),
      dronecan_(scenario.firmware.esc.protocol == app::EscProtocol::kDroneCan),
      dc_(scenario.firmware.esc.dronecan),
      raw_rx_(protocol::dronecan::kTransferTimeoutNs),
      eta_(scenario.initial_eta),
      nu_(scenario.initial_nu),
      envelope_(scenario.envelope) {
  if (scenario.esc_fault_thruster >= 0) {
    esc_fault_index_ = scenario.esc_fault_thruster;
    esc_fault_tick_ = static_cast<std::uint64_t>(std::llround(scenario.esc_fault_at_s / dt_s_));
    esc_fault_silent_ = scenario.esc_fault_silent;
  }
  for (const NavGlitch& g : scenario.nav_glitches) {
    if (glitch_count_ == glitches_.size()) {
      break;  // the scenario loader refuses more entries than this
    }
    GlitchWindow& w = glitches_[glitch_count_++];
    w.kind = g.kind;
    w.start = static_cast<std::uint64_t>(std::llround(g.start_s / dt_s_));
    w.end =
        w.start + std::max<std::uint64_t>(1U, static_cast<std::uint64_t>(std::llround(g.duration_s / dt_s_)));
    w.magnitude = g.magnitude;
  }
  bank_.init(scenario.plant_thrusters.layout, scenario.thruster_dynamics, scenario.thruster_time_constant_s,
             scenario.command_timeout_s, scenario.thrust_gain);
  ocean_.init(scenario.current);
  noise_.init(scenario.noise, dt_s_);
  const SensorNoiseParams& n = scenario.noise;
  noise_enabled_ = noise_.drifts() || !(n.eta_sigma.isZero(0.0) && n.eta_bias.isZero(0.0) &&
                                        n.nu_sigma.isZero(0.0) && n.nu_bias.isZero(0.0));
  // The routing table: one line per received frame (auv_sim's kernel filter list is derived from it).
  static_cast<void>(rx_.attach<&SimNode::onCommand>(cmd_rx_, *this));
  static_cast<void>(rx_.observe<&SimNode::onStatus>(protocol::ControllerStatusCodec::kId, *this));
  if (dronecan_) {
    namespace dc = protocol::dronecan;
    static_cast<void>(rx_.attachFrames<&SimNode::onRawCommandFrame>(dc::messageFilter(dc::kRawCommandTypeId),
                                                                    *this, &raw_counters_));
    status_every_ = std::max<std::uint64_t>(
        1U, static_cast<std::uint64_t>(std::llround(1.0 / (dc_.status_rate_hz * dt_s_))));
  }
}

void SimNode::sendEscStatus(std::uint64_t tick) {
  namespace dc = protocol::dronecan;
  const auto n = static_cast<std::uint64_t>(thruster_count_);
  for (int i = 0; i < thruster_count_; ++i) {
    const auto s = static_cast<std::size_t>(i);
    // ESC i reports at its own phase of the report period (real ESCs are not synchronised).
    const std::uint64_t phase = (static_cast<std::uint64_t>(i) * status_every_ / n) % status_every_;
    if (tick % status_every_ != phase) {
      continue;
    }
    if (escFaulted(tick) && i == esc_fault_index_) {
      if (esc_fault_silent_) {
        continue;  // a dead ESC (power or bus lost) says nothing
      }
      ++error_count_[s];  // a stalled motor: the ESC counts a new error every report
    }
    dc::EscStatusMsg msg{};
    msg.error_count = error_count_[s];
    msg.voltage_V = kEscVoltage_V;
    msg.temperature_K = kEscTemperature_K;
    msg.power_rating_pct =
        static_cast<std::uint8_t>(std::lround(std::min(1.0, std::abs(command_[i])) * 100.0));
    msg.esc_index = dc_.esc_index[s];
    dc::TxFrames frames{};
    const dc::Transport t =
        dc_.transport == app::EscTransport::kFd ? dc::Transport::kFd : dc::Transport::kClassic;
    const auto node = static_cast<std::uint8_t>(dc_.esc_node_id_base + dc_.esc_index[s]);
    if (!dc::encodeEscStatus(msg, dc_.priority, node, status_tid_[s], t, frames)) {
      continue;
    }
    status_tid_[s] = static_cast<std::uint8_t>((status_tid_[s] + 1U) & 0x1FU);
    ++stats_.esc_status_sent;
    for (std::size_t f = 0U; f < frames.count; ++f) {
      static_cast<void>(hal::sendCounted(*port_, frames.frame[f], stats_.tx));
    }
  }
}

void SimNode::onRawCommandFrame(const hal::CanFrame& frame, std::uint64_t now_ns) {
  ++from_controller_;
  protocol::dronecan::RawCommandMsg msg{};
  std::uint8_t source = 0U;
  const bool complete = raw_rx_.offer(frame, now_ns, msg, source);
  raw_counters_ = protocol::dronecan::toRxCounters(raw_rx_.counters());
  if (!complete || source != dc_.node_id) {
    return;
  }
  ++stats_.raw_commands;
  if (drain_mode_ == DrainMode::kIgnore) {
    return;
  }
  raw_ = msg;
  have_raw_ = true;
}

void SimNode::applyRawCommand(const protocol::dronecan::RawCommandMsg& msg, std::uint64_t tick) {
  for (int i = 0; i < thruster_count_; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const std::uint8_t e = dc_.esc_index[s];
    // An ESC whose element the transfer does not carry stops (it has no setpoint).
    const double u =
        e < msg.count ? static_cast<double>(dc_.direction[s]) * protocol::dronecan::fromRawCommand(msg.cmd[e])
                      : 0.0;
    command_[i] = std::clamp(u, -1.0, 1.0);  // −8192/8191 is a hair below −1
  }
  ++stats_.raw_applied;
  bank_.setCommands(command_, timeOf(tick));
}

std::uint64_t SimNode::nsOf(std::uint64_t tick) const {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(tick) * dt_s_ * kNsPerS));
}

void SimNode::sendEscFeedback(std::uint64_t tick) {
  protocol::EscFeedbackMsg msg;
  msg.thrust_N = bank_.thrusts();
  msg.fault_mask = escFaulted(tick) ? static_cast<std::uint8_t>(1U << esc_fault_index_) : std::uint8_t{0U};
  hal::CanFrame frame{};
  if (protocol::EscFeedbackCodec::encode(msg, esc_counter_.next(), frame) ==
      protocol::EncodeStatus::kNonFinite) {
    return;
  }
  ++stats_.esc_feedback_sent;
  static_cast<void>(hal::sendCounted(*port_, frame, stats_.tx));
}

void SimNode::publish(std::uint64_t tick) {
  operator_.publish(tick, *port_, stats_.tx);
  if (dronecan_) {
    sendEscStatus(tick);
  } else if (tick % kEscFeedbackEvery == 0U || (esc_fault_index_ >= 0 && tick == esc_fault_tick_)) {
    // Every kEscFeedbackEvery ticks, and at once on the tick a thruster fails (an ESC reports a fault on
    // change).
    sendEscFeedback(tick);
  }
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
  nav_msg_.eta = measurement_.eta;
  nav_msg_.nu = measurement_.nu;
  nav_msg_.tick = static_cast<std::uint32_t>(tick);
  if (glitch_count_ > 0U && applyGlitches(tick)) {
    ++stats_.nav_glitched;
  }
  have_nav_ = false;
  hal::CanFrame frame{};
  // Never a clamped value: beyond the DBC range the frame carries the out-of-range marker (SimNode.hpp).
  const protocol::EncodeStatus st = protocol::NavStateCodec::encode(nav_msg_, nav_counter_.next(), frame,
                                                                    protocol::NavStateCodec::Overflow::kMark);
  if (st == protocol::EncodeStatus::kNonFinite) {
    return;  // a diverged plant publishes nothing; the controller goes stale and stops the thrusters
  }
  if (st == protocol::EncodeStatus::kSaturated) {
    ++stats_.nav_out_of_range;
  }
  have_nav_ = true;
  ++stats_.nav_sent;
  static_cast<void>(hal::sendCounted(*port_, frame, stats_.tx));
}

bool SimNode::applyGlitches(std::uint64_t tick) {
  bool altered = false;
  for (std::size_t i = 0U; i < glitch_count_; ++i) {
    GlitchWindow& w = glitches_[i];
    if (tick < w.start || tick >= w.end) {
      continue;
    }
    altered = true;
    switch (w.kind) {
      case NavGlitchKind::kJump:
        nav_msg_.eta(0) += w.magnitude;
        break;
      case NavGlitchKind::kVelocity:
        nav_msg_.nu(0) += w.magnitude;
        break;
      case NavGlitchKind::kFreeze:
        if (!w.have_frozen) {
          w.have_frozen = true;  // the window's first sample is sent as it is, then again and again
          w.frozen_eta = nav_msg_.eta;
          w.frozen_nu = nav_msg_.nu;
        }
        nav_msg_.eta = w.frozen_eta;
        nav_msg_.nu = w.frozen_nu;
        break;
    }
  }
  return altered;
}

bool SimNode::republish() {
  if (!have_nav_) {
    return false;
  }
  hal::CanFrame frame{};
  if (protocol::NavStateCodec::encode(nav_msg_, nav_counter_.next(), frame,
                                      protocol::NavStateCodec::Overflow::kMark) ==
      protocol::EncodeStatus::kNonFinite) {
    return false;
  }
  ++stats_.nav_sent;
  ++stats_.nav_resends;
  return hal::sendCounted(*port_, frame, stats_.tx) == hal::IoResult::kOk;
}

int SimNode::drain(std::uint64_t tick, DrainMode mode) {
  drain_mode_ = mode;
  drain_tick_ = tick;
  from_controller_ = 0;
  have_newest_ = false;
  have_raw_ = have_raw_ && mode != DrainMode::kIgnore;
  static_cast<void>(rx_.drain(*port_, nsOf(tick), kMaxFramesPerReceive));
  stats_.rx_unknown_id = rx_.unknownIds();
  return from_controller_;
}

void SimNode::onStatus(protocol::RxResult /*r*/, std::uint64_t /*now_ns*/) {
  ++stats_.status_frames;
  ++from_controller_;
}

void SimNode::onCommand(protocol::RxResult r, std::uint64_t now_ns) {
  ++from_controller_;
  protocol::ThrusterCmdMsg msg;
  if (r != protocol::RxResult::kAccepted || cmd_rx_.latest(now_ns, msg) != protocol::Freshness::kFresh) {
    return;
  }
  switch (drain_mode_) {
    case DrainMode::kIgnore:
      ++stats_.ignored_commands;
      break;
    case DrainMode::kAnswer:
      if (answered_ || msg.nav_tick != static_cast<std::uint32_t>(drain_tick_)) {
        ++stats_.ignored_commands;  // a late answer, a Standby frame between samples, or a duplicate
        return;
      }
      if (dronecan_) {
        // The pacing frame: the ESCs take the RawCommand that preceded it (none: they hold their setpoint).
        if (have_raw_) {
          applyRawCommand(raw_, drain_tick_);
          have_raw_ = false;
        }
      } else {
        applyCommand(msg, drain_tick_);
      }
      answered_ = true;
      answered_tick_ = drain_tick_;
      break;
    case DrainMode::kNewest:
      if (have_newest_) {
        ++stats_.ignored_commands;  // superseded by a newer frame in the same drain
      }
      newest_ = msg;
      have_newest_ = true;
      break;
  }
}

int SimNode::drainPending(std::uint64_t tick) {
  return drain(tick, DrainMode::kIgnore);
}

void SimNode::applyCommand(const protocol::ThrusterCmdMsg& msg, std::uint64_t tick) {
  if (msg.readiness == protocol::ThrusterReadiness::kEngaged) {
    command_ = msg.command;
    ++stats_.commands_applied;
  } else {
    command_.setZero();
    ++stats_.standby_commands;
  }
  bank_.setCommands(command_, timeOf(tick));
}

bool SimNode::receive(std::uint64_t tick) {
  if (answered_ && answered_tick_ != tick) {
    answered_ = false;
  }
  static_cast<void>(drain(tick, DrainMode::kAnswer));
  return answered_;
}

bool SimNode::receiveLatest(std::uint64_t tick) {
  static_cast<void>(drain(tick, DrainMode::kNewest));
  if (dronecan_) {
    const bool applied = have_raw_;
    if (have_raw_) {
      applyRawCommand(raw_, tick);
      have_raw_ = false;
    }
    return applied;
  }
  if (have_newest_) {
    applyCommand(newest_, tick);
  }
  return have_newest_;
}

void SimNode::advance(std::uint64_t tick) {
  const double h = dt_s_ / static_cast<double>(substeps_);
  double t = timeOf(tick);
  if (escFaulted(tick) && command_[esc_fault_index_] != 0.0) {
    command_[esc_fault_index_] = 0.0;  // a dead thruster turns no propeller, whatever it was told
    bank_.setCommand(esc_fault_index_, 0.0, t);
  }
  State12 x;
  x << eta_, nu_;
  for (int s = 0; s < substeps_; ++s) {
    bank_.step(t, h);
    tau_ = bank_.wrench(b_);
    const auto f = [this](double /*t*/, const State12& xs) -> State12 {
      return plant_->derivative(xs, tau_, current_);  // [η̇; ν̇], one call per stage
    };
    x = rk4Step(f, t, x, h);
    t += h;
  }
  eta_ = x.head<6>();
  nu_ = x.tail<6>();
  if (!divergence_.diverged()) {
    const EnvelopeViolation v = checkEnvelope(eta_, nu_, envelope_);
    if (v != EnvelopeViolation::kNone) {
      divergence_ = Divergence{v, tick, timeOf(tick + 1U), eta_, nu_};
    }
  }
}

}  // namespace auv::sim
