// ControllerNode.cpp — see ControllerNode.hpp.
//
// EscFeedback: every valid report's fault mask is handed to the law when it changes (ControlLaw::
// setFaultedThrusters): a faulted thruster leaves the allocation on the iteration the report arrives and the
// others carry the wrench; a report with the bit cleared brings it back. A stale or missing report changes
// nothing (ESCs that do not report keep every thruster in; a fault stays latched until a valid report clears
// it). Losing so many thrusters that the wrench cannot be produced is the core's kFaultNoThrusters → fault.
// An EscHealth source (EscHealth.hpp) adds its failed slots to the same mask: the law gets the union.
#include "app/ControllerNode.hpp"

#include <type_traits>

namespace auv::app {

// The wire vocabulary (protocol/WireTypes.hpp) and the core's must be the same types: messages are handed
// to the law and back without a copy.
static_assert(protocol::kWireDof == core::kDof);
static_assert(protocol::kWireThrusterSlots == core::kMaxThrusters);
static_assert(std::is_same_v<protocol::WireVector6, core::Vector6>);
static_assert(std::is_same_v<protocol::WireThrusterVector, core::ThrusterVector>);

ControllerNode::ControllerNode(hal::CanPort& port, ControlLaw& law, ActuatorOutput& output,
                               const ControllerNodeConfig& config, EscHealth* health)
    : port_(&port),
      law_(&law),
      output_(&output),
      health_(health),
      config_(config),
      supervisor_(config.supervisor),
      nav_rx_(config.supervisor.nav_timeout_ns),
      nav_gate_(config.nav_gate, config.period_ns, config.supervisor.nav_timeout_ns),
      // Operator commands are acted on when they arrive (command_new); the channel's timeout only bounds how
      // long the latest one may be read back. An AUV does not need an operator link to keep running.
      op_rx_(config.supervisor.nav_timeout_ns),
      esc_rx_(config.esc_timeout_ns) {
  if (config_.status_every == 0U) {
    config_.status_every = 1U;
  }
  // The routing table: one line per received frame (its filter is derived from it).
  static_cast<void>(rx_.attach<&ControllerNode::onNav>(nav_rx_, *this));
  static_cast<void>(rx_.attach<&ControllerNode::onOperator>(op_rx_, *this));
  static_cast<void>(rx_.attach<&ControllerNode::onEscFeedback>(esc_rx_, *this));
  if (health_ != nullptr) {
    static_cast<void>(
        rx_.attachFrames<&ControllerNode::onEscHealthFrame>(health_->filter(), *this, &health_->counters()));
  }
}

ControllerNode::ControllerNode(hal::CanPort& port, ControlLaw& law, ActuatorOutput& output,
                               const ControllerNodeConfig& config)
    : ControllerNode(port, law, output, config, nullptr) {}

ControllerNode::ControllerNode(hal::CanPort& port, ControlLaw& law, const ControllerNodeConfig& config)
    : ControllerNode(port, law, default_output_, config, nullptr) {}

void ControllerNode::drain(std::uint64_t now_ns) {
  nav_new_ = false;
  nav_invalid_ = false;
  op_new_ = false;
  if (rx_.drain(*port_, now_ns, kMaxFramesPerTick) == kMaxFramesPerTick) {
    ++stats_.rx_drain_limit;
  }
}

void ControllerNode::onNav(protocol::RxResult r, std::uint64_t now_ns) {
  bool accepted = r == protocol::RxResult::kAccepted;
  bool invalid = r == protocol::RxResult::kOutOfRange;
  if (accepted && nav_gate_.enabled()) {
    // The channel has just accepted it (age 0): judge it, and keep it only if it passes.
    protocol::NavStateMsg msg{};
    static_cast<void>(nav_rx_.latest(now_ns, msg));
    if (passes(nav_gate_.check(msg.eta, msg.nu, msg.tick))) {
      held_nav_ = msg;
      held_ns_ = now_ns;
      have_held_ = true;
    } else {
      accepted = false;
      invalid = true;  // implausible: handled as invalid content (see the file comment of the header)
    }
  }
  nav_new_ = nav_new_ || accepted;
  nav_invalid_ = nav_invalid_ || invalid;
}

void ControllerNode::onOperator(protocol::RxResult r, std::uint64_t now_ns) {
  protocol::EStopArmMsg op{};
  if (r == protocol::RxResult::kAccepted && op_rx_.latest(now_ns, op) == protocol::Freshness::kFresh) {
    // Two commands in one iteration: the later one wins, except that an EStop is never overwritten.
    if (!(op_new_ && op_command_ == protocol::OperatorCommand::kEStop)) {
      op_command_ = op.command;
    }
    op_new_ = true;
  }
}

void ControllerNode::onEscFeedback(protocol::RxResult r, std::uint64_t now_ns) {
  if (r == protocol::RxResult::kAccepted && esc_rx_.latest(now_ns, esc_) == protocol::Freshness::kFresh) {
    feedback_mask_ = esc_.fault_mask;
    applyFaultMask();
  }
}

void ControllerNode::onEscHealthFrame(const hal::CanFrame& frame, std::uint64_t now_ns) {
  health_->onFrame(frame, now_ns);
}

void ControllerNode::applyFaultMask() {
  const auto mask = static_cast<std::uint8_t>(feedback_mask_ | health_mask_);
  if (mask != faulted_mask_) {
    // The set of faulted thrusters changed: the allocation drops or regains them now.
    faulted_mask_ = mask;
    law_->setFaultedThrusters(faulted_mask_);
    ++stats_.esc_fault_changes;
  }
}

const NodeTelemetry& ControllerNode::tick(std::uint64_t now_ns, const LoopTiming& timing) {
  ++stats_.iterations;
  drain(now_ns);

  protocol::NavStateMsg nav{};
  bool fresh = nav_rx_.latest(now_ns, nav) == protocol::Freshness::kFresh;
  bool have_nav = nav_rx_.hasData();
  std::uint64_t nav_age_ns = have_nav ? nav_rx_.ageNs(now_ns) : 0U;
  if (nav_gate_.enabled()) {
    // The node's navigation is the last sample the gate passed, aged from its own receive time: the
    // channel's newest may be a rejected one, which must neither be flown on nor refresh freshness. (The
    // read above still counts the channel's stale reads as without the gate.)
    have_nav = have_held_;
    nav_age_ns = (have_held_ && now_ns > held_ns_) ? now_ns - held_ns_ : 0U;
    fresh = have_held_ && nav_age_ns <= config_.supervisor.nav_timeout_ns;
    nav = fresh ? held_nav_ : protocol::NavStateMsg{};
  }
  const bool new_sample = fresh && nav_new_ && (!have_answered_ || nav.tick != last_answered_tick_);
  const bool repeated_sample = fresh && nav_new_ && !new_sample;  // a resend of the sample last answered
  if (health_ != nullptr && (config_.lock_step ? new_sample : true)) {
    // Supervision time: the sample's time in lock-step (reproducible), the clock when free-running.
    const std::uint64_t time_ns =
        config_.lock_step ? static_cast<std::uint64_t>(nav.tick) * config_.period_ns : now_ns;
    health_mask_ = health_->update(time_ns);
    applyFaultMask();
  }

  SupervisorInput in;
  in.now_ns = now_ns;
  in.nav_fresh_valid = fresh && nav_new_;
  in.nav_age_ns = have_nav ? nav_age_ns : SupervisorInput::kNavNever;
  in.nav_invalid = nav_invalid_;
  // The sample the law would use this tick is the one checked against the vehicle envelope, so a sample
  // outside it faults before it is flown on (zero command on this tick).
  in.nav_sample = fresh;
  in.nav_eta = nav.eta;
  in.nav_nu = nav.nu;
  in.command = op_command_;
  in.command_new = op_new_;
  in.last_step_faults = last_step_faults_;
  in.last_step_output_finite = last_step_finite_;
  in.last_step_ns = timing.last_iteration_done_ns;
  const SupervisorDecision& decision = supervisor_.update(in);
  if ((decision.conditions & kReasonNavStale) != 0U) {
    // Stale navigation has been seen (and acted on) on this tick: the gate's reference no longer counts, the
    // next sample seeds it (NavPlausibility.hpp: a re-seed in the same tick would hide the stale fault).
    nav_gate_.reseed();
  }
  if (decision.transitioned && decision.state == SupervisorState::kArmed) {
    // Reset on the first step after arming, with that step's measurement: the Arm frame and the next sample
    // may arrive in different iterations (SocketCAN) or in one (in-process bus) — both reset at the same
    // pose.
    reset_pending_ = true;
  }

  NodeTelemetry& t = telemetry_;
  t.iteration = stats_.iterations;
  t.now_ns = now_ns;
  t.nav_new = nav_new_;
  t.answered = false;
  t.stepped = false;
  t.state = decision.state;
  if (fresh) {
    t.nav_tick = nav.tick;
    t.measurement.eta = nav.eta;
    t.measurement.nu = nav.nu;
  }

  const bool may_step = decision.run_law && fresh && (config_.lock_step ? new_sample : true);
  core::ThrusterVector command = core::ThrusterVector::Zero();
  protocol::ThrusterReadiness readiness = protocol::ThrusterReadiness::kStandby;
  if (may_step) {
    if (reset_pending_) {
      reset_pending_ = false;
      ++stats_.resets;
      law_tick_ = 0U;
      if (!law_->reset(nav.eta)) {
        last_step_faults_ = core::kFaultNoThrusters;  // fatal: the supervisor faults on the next iteration
      }
    }
    const std::uint64_t law_tick = config_.lock_step ? static_cast<std::uint64_t>(nav.tick) : law_tick_;
    ++law_tick_;
    const core::CoreOutput& out = law_->step(t.measurement, law_tick);
    ++stats_.steps;
    t.stepped = true;
    t.output = out;
    last_step_faults_ = out.faults;
    last_step_finite_ = out.allocation.command.allFinite();
    readiness = Supervisor::gateCommand(decision, out.allocation.command, command);
    if (out.safe_state) {
      readiness = protocol::ThrusterReadiness::kStandby;
      command.setZero();
    }
  }

  if (config_.lock_step) {
    if (new_sample) {
      sendCommand(command, nav.tick, readiness, nav.tick);
      have_answered_ = true;
      last_answered_tick_ = nav.tick;
      last_answer_ = command;
      last_answer_readiness_ = readiness;
      t.answered = true;
      ++stats_.answers;
    } else if (repeated_sample) {
      // The peer did not see our answer and asked again: answer the same, never step twice for one sample.
      command = decision.engage ? last_answer_ : core::ThrusterVector::Zero();
      readiness = decision.engage ? last_answer_readiness_ : protocol::ThrusterReadiness::kStandby;
      sendCommand(command, nav.tick, readiness, nav.tick);
    } else if (!decision.engage && have_answered_) {
      // Keep the ESCs in Standby between samples. Not before the first answer: a Standby carrying NavTick 0
      // then would read as the answer to sample 0 (the simulator finds us by ControllerStatus instead).
      sendCommand(command, last_answered_tick_, readiness, last_answered_tick_);
    }
  } else {
    sendCommand(command, fresh ? nav.tick : last_answered_tick_, readiness, stats_.iterations);
    if (fresh) {
      last_answered_tick_ = nav.tick;
      have_answered_ = true;
      t.answered = nav_new_;
      stats_.answers += nav_new_ ? 1U : 0U;
    }
  }
  t.command = command;
  t.readiness = readiness;
  t.status_flags = decision.fault_reasons | decision.core_faults | decision.conditions;

  if ((stats_.iterations - 1U) % config_.status_every == 0U) {
    sendStatus(timing);
  }
  return t;
}

void ControllerNode::sendCommand(const core::ThrusterVector& command, std::uint32_t nav_tick,
                                 protocol::ThrusterReadiness readiness, std::uint64_t period) {
  output_->write(ActuatorCommand{&command, nav_tick, readiness, period}, *port_, stats_.tx);
}

void ControllerNode::sendStatus(const LoopTiming& timing) {
  const SupervisorDecision& d = supervisor_.decision();
  protocol::ControllerStatusMsg msg;
  msg.state = d.state;
  msg.fault_flags = d.fault_reasons | d.core_faults | d.conditions;
  msg.overrun_count = timing.overruns;
  msg.worst_step_us = timing.worst_step_us;
  msg.tick = static_cast<std::uint32_t>(stats_.iterations);
  msg.rx = protocol::summarize(rx_.total());
  hal::CanFrame frame{};
  if (protocol::ControllerStatusCodec::encode(msg, status_counter_.next(), frame) ==
      protocol::EncodeStatus::kNonFinite) {
    return;
  }
  if (hal::sendCounted(*port_, frame, stats_.tx) == hal::IoResult::kOk) {
    ++stats_.status_sent;
  }
}

}  // namespace auv::app
