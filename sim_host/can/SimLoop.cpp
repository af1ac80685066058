// SimLoop.cpp — see SimLoop.hpp.
#include "sim_host/can/SimLoop.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace auv::sim {

namespace {
constexpr std::uint64_t kPeerPollNs = 10'000'000U;  //!< longest single wait while looking for the peer [ns]
constexpr int kMaxStartDrains =
    1024;  //!< bound of the start-up drain (× SimNode::kMaxFramesPerReceive frames)

void line(std::string& out, const char* key, std::uint64_t v) {
  out += key;
  out += '=';
  out += std::to_string(v);
  out += '\n';
}
void line(std::string& out, const char* key, const char* v) {
  out += key;
  out += '=';
  out += v;
  out += '\n';
}
void line(std::string& out, const char* key, double v) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), v);
  out += key;
  out += '=';
  out.append(buf, r.ptr);
  out += '\n';
}
}  // namespace

const char* simModeName(SimMode mode) {
  return mode == SimMode::kLockStep ? "lockstep" : "realtime";
}

const char* simLoopEndName(SimLoopEnd end) {
  switch (end) {
    case SimLoopEnd::kCompleted:
      return "completed";
    case SimLoopEnd::kStopped:
      return "stopped";
    case SimLoopEnd::kGaveUp:
      return "gave_up";
    case SimLoopEnd::kNoPeer:
      return "no_peer";
    case SimLoopEnd::kDiverged:
      return "diverged";
  }
  return "?";
}

std::string formatSummary(const SimLoopSummary& s) {
  std::string o;
  line(o, "mode", simModeName(s.mode));
  line(o, "end", simLoopEndName(s.end));
  line(o, "ticks", s.ticks);
  line(o, "resends", s.resends);
  line(o, "cmd_accepted", std::uint64_t{s.cmd.accepted});
  line(o, "cmd_bad_length", std::uint64_t{s.cmd.bad_length});
  line(o, "cmd_bad_crc", std::uint64_t{s.cmd.bad_crc});
  line(o, "cmd_counter_jump", std::uint64_t{s.cmd.counter_jump});
  line(o, "cmd_out_of_range", std::uint64_t{s.cmd.out_of_range});
  line(o, "cmd_stale", std::uint64_t{s.cmd.stale});
  line(o, "commands_applied", s.node.commands_applied);
  line(o, "standby_commands", s.node.standby_commands);
  line(o, "ignored_commands", s.node.ignored_commands);
  line(o, "status_frames", s.node.status_frames);
  line(o, "rx_unknown_id", std::uint64_t{s.node.rx_unknown_id});
  line(o, "tx_would_block", std::uint64_t{s.node.tx.would_block});
  line(o, "tx_errors", std::uint64_t{s.node.tx.errors});
  line(o, "nav_sent", s.node.nav_sent);
  line(o, "nav_out_of_range", s.node.nav_out_of_range);
  line(o, "esc_feedback_sent", s.node.esc_feedback_sent);
  line(o, "operator_frames", std::uint64_t{s.operator_frames});
  line(o, "late_ticks", s.late_ticks);
  line(o, "plant_rows", s.plant_rows);
  line(o, "wall_s", s.wall_s);
  if (s.divergence.diverged()) {
    const Divergence& d = s.divergence;
    line(o, "diverged_t_s", d.t_s);
    line(o, "diverged_reason", violationName(d.what));
    std::string eta;
    std::string nu;
    for (int i = 0; i < 6; ++i) {
      eta += (i == 0 ? "" : ",") + std::to_string(d.eta[i]);
      nu += (i == 0 ? "" : ",") + std::to_string(d.nu[i]);
    }
    line(o, "diverged_eta", eta.c_str());
    line(o, "diverged_nu", nu.c_str());
  }
  if (s.dronecan) {
    const protocol::RxCounters r = protocol::dronecan::toRxCounters(s.raw);
    line(o, "esc_protocol", "dronecan");
    line(o, "raw_commands", s.node.raw_commands);
    line(o, "raw_applied", s.node.raw_applied);
    line(o, "raw_rejected",
         std::uint64_t{r.bad_length} + r.bad_crc + r.counter_jump + r.out_of_range + r.unknown_id);
    line(o, "esc_status_sent", s.node.esc_status_sent);
  }
  return o;
}

SimLoop::SimLoop(SimNode& sim, hal::Clock& clock, PlantCsv* csv, const SimLoopOptions& options)
    : sim_(&sim), clock_(&clock), port_(&sim.port()), csv_(csv), options_(options) {}

SimLoopEnd SimLoop::run(const std::atomic<bool>& stop) {
  start_ns_ = clock_->nowNs();
  if (!waitForPeer(stop)) {
    end_ns_ = clock_->nowNs();
    return end_;
  }
  start_ns_ = clock_->nowNs();
  end_ = options_.mode == SimMode::kLockStep ? runLockStep(stop) : runRealtime(stop);
  end_ns_ = clock_->nowNs();
  return end_;
}

bool SimLoop::waitForPeer(const std::atomic<bool>& stop) {
  if (options_.peer_wait_ns == 0U) {
    return true;
  }
  const std::uint64_t t0 = clock_->nowNs();
  for (;;) {
    if (sim_->drainPending(0U) > 0) {
      // Empty the queue (bounded): a frame the controller sent before tick 0 — a Standby with NavTick 0
      // while it has answered nothing yet — must not be taken for its answer to NavState 0. Then start at
      // once: the controller has just sent, so it is waiting for a frame.
      for (int i = 0; i < kMaxStartDrains && sim_->drainPending(0U) > 0; ++i) {
      }
      return true;
    }
    if (stop.load()) {
      end_ = SimLoopEnd::kStopped;
      return false;
    }
    const std::uint64_t now = clock_->nowNs();
    const std::uint64_t waited = now - t0;
    if (waited >= options_.peer_wait_ns) {
      end_ = SimLoopEnd::kNoPeer;
      return false;
    }
    static_cast<void>(port_->service(now));
    static_cast<void>(port_->waitReadable(std::min(kPeerPollNs, options_.peer_wait_ns - waited)));
  }
}

void SimLoop::finishTick(std::uint64_t k) {
  sim_->advance(k);
  if (csv_ != nullptr) {
    csv_->add(k, sim_->eta(), sim_->nu(), sim_->thrusts(), sim_->lastCommand());
  }
  ticks_ = k + 1U;
}

SimLoopEnd SimLoop::runLockStep(const std::atomic<bool>& stop) {
  std::uint64_t last_answer_ns = clock_->nowNs();
  for (std::uint64_t k = 0; k < options_.ticks; ++k) {
    if (stop.load()) {
      return SimLoopEnd::kStopped;
    }
    sim_->publish(k);
    std::uint64_t resend_at = clock_->nowNs() + options_.answer_timeout_ns;
    while (!sim_->receive(k)) {
      if (stop.load()) {
        return SimLoopEnd::kStopped;
      }
      const std::uint64_t now = clock_->nowNs();
      const std::uint64_t give_up_at = last_answer_ns + options_.give_up_ns;
      if (now >= give_up_at) {
        return SimLoopEnd::kGaveUp;
      }
      if (now >= resend_at) {
        static_cast<void>(sim_->republish());  // same sample, new alive counter (counted in SimNodeStats)
        resend_at = now + options_.answer_timeout_ns;
      }
      static_cast<void>(port_->service(now));
      static_cast<void>(port_->waitReadable(std::min(resend_at, give_up_at) - now));
    }
    last_answer_ns = clock_->nowNs();
    finishTick(k);
    if (sim_->divergence().diverged()) {
      return SimLoopEnd::kDiverged;
    }
  }
  return SimLoopEnd::kCompleted;
}

SimLoopEnd SimLoop::runRealtime(const std::atomic<bool>& stop) {
  const auto period_ns = static_cast<std::uint64_t>(std::llround(sim_->dt() * 1e9));
  std::uint64_t next = clock_->nowNs();
  if (options_.ticks > 0U) {
    sim_->publish(0U);
  }
  for (std::uint64_t k = 0; k < options_.ticks; ++k) {
    next += period_ns;
    if (clock_->sleepUntil(next) != hal::SleepResult::kOk) {
      ++late_ticks_;  // woke late (or the sleep failed): run the tick now, keep the absolute schedule
    }
    if (stop.load()) {
      return SimLoopEnd::kStopped;
    }
    static_cast<void>(sim_->receiveLatest(k));
    finishTick(k);
    if (sim_->divergence().diverged()) {
      return SimLoopEnd::kDiverged;
    }
    static_cast<void>(port_->service(clock_->nowNs()));
    if (k + 1U < options_.ticks) {
      sim_->publish(k + 1U);
    }
  }
  return SimLoopEnd::kCompleted;
}

SimLoopSummary SimLoop::summary() const {
  SimLoopSummary s;
  s.mode = options_.mode;
  s.end = end_;
  s.ticks = ticks_;
  s.resends = sim_->stats().nav_resends;
  s.late_ticks = late_ticks_;
  s.cmd = sim_->commandCounters();
  s.node = sim_->stats();
  s.dronecan = sim_->droneCan();
  s.divergence = sim_->divergence();
  s.raw = sim_->rawCommandCounters();
  s.operator_frames = sim_->operatorConsole().framesSent();
  s.plant_rows = csv_ != nullptr ? csv_->rows() : 0U;
  s.wall_s = end_ns_ > start_ns_ ? static_cast<double>(end_ns_ - start_ns_) * 1e-9 : 0.0;
  return s;
}

}  // namespace auv::sim
