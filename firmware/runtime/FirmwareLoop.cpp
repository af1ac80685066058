// FirmwareLoop.cpp — see FirmwareLoop.hpp.
#include "runtime/FirmwareLoop.hpp"

#include <pthread.h>

#include <algorithm>

#include "runtime/LoopTimer.hpp"

namespace auv::runtime {

namespace {

constexpr std::uint64_t kNsPerUs = 1000U;

/// Touch a stack region once so the loop never takes a page fault growing its stack
/// (docs/realtime-and-can.md §2; with mlockall(MCL_FUTURE) the pages then stay resident).
void prefaultStack() {
  constexpr std::size_t kBytes = std::size_t{64} * 1024U;  //!< [byte] far above the loop's need (a few kB)
  volatile unsigned char buffer[kBytes];
  for (std::size_t i = 0; i < kBytes; i += 4096U) {
    buffer[i] = 0U;
  }
  static_cast<void>(buffer[0]);
}

}  // namespace

FirmwareLoop::FirmwareLoop(hal::CanPort& port, hal::Clock& clock, app::ControllerNode& node,
                           TelemetryRing* ring, const LoopOptions& options)
    : port_(&port), clock_(&clock), node_(&node), ring_(ring), options_(options) {
  if (options_.period_ns == 0U) {
    options_.period_ns = 1'000'000U;
  }
  if (options_.poll_ns == 0U) {
    options_.poll_ns = options_.period_ns;
  }
}

void FirmwareLoop::iterate(std::uint64_t now_ns) {
  const app::NodeTelemetry& t = node_->tick(now_ns, timing_);
  const bool up = port_->service(now_ns);
  if (link_was_up_ && !up) {
    ++stats_.link_down_events;
    link_down_pub_.store(stats_.link_down_events, std::memory_order_relaxed);
  }
  link_was_up_ = up;
  link_up_pub_.store(up, std::memory_order_relaxed);
  state_pub_.store(static_cast<std::uint8_t>(t.state), std::memory_order_relaxed);
  if (ring_ != nullptr &&
      telemetry::TelemetryRecord::selects(t, options_.telemetry_every, options_.lock_step)) {
    if (ring_->tryPush(telemetry::TelemetryRecord::fromNode(t, options_.lock_step))) {
      ++stats_.telemetry_pushed;
    } else {
      ++stats_.telemetry_dropped;
    }
  }
  const std::uint64_t done = clock_->nowNs();
  ++stats_.iterations;
  heartbeat_pub_.store(static_cast<std::uint32_t>(stats_.iterations), std::memory_order_relaxed);
  stats_.worst_step_ns = std::max(stats_.worst_step_ns, done - now_ns);
  timing_.last_iteration_done_ns = done;
  timing_.worst_step_us =
      static_cast<std::uint32_t>(std::min<std::uint64_t>(stats_.worst_step_ns / kNsPerUs, 0xFFFF'FFFFU));
}

void FirmwareLoop::run(const std::atomic<bool>& stop) {
  prefaultStack();
  link_was_up_ = port_->status().link_up;
  static_cast<void>(pthread_setname_np(pthread_self(), "auv_fw_loop"));  // start-up of this thread is over

  if (options_.lock_step) {
    while (!stop.load(std::memory_order_relaxed)) {
      if (port_->waitReadable(options_.poll_ns) == hal::WaitResult::kCannotWait &&
          clock_->sleepUntil(clock_->nowNs() + options_.poll_ns) == hal::SleepResult::kError) {
        ++stats_.sleep_errors;  // port closed: nothing to wait on, pace on the clock
      }
      const std::uint64_t now = clock_->nowNs();
      if (options_.end_ns != 0U && now >= options_.end_ns) {
        break;
      }
      iterate(now);
    }
  } else {
    LoopTimer timer(clock_->nowNs(), options_.period_ns);
    while (!stop.load(std::memory_order_relaxed)) {
      const std::uint64_t deadline = timer.deadline();
      if (clock_->sleepUntil(deadline) == hal::SleepResult::kError) {
        ++stats_.sleep_errors;
      }
      const std::uint64_t now = clock_->nowNs();
      if (options_.end_ns != 0U && now >= options_.end_ns) {
        break;
      }
      const std::uint64_t latency = now > deadline ? now - deadline : 0U;
      stats_.worst_wake_latency_ns = std::max(stats_.worst_wake_latency_ns, latency);
      // The bin index is at most kLatencyBins − 1, so it fits size_t on 32-bit targets too.
      const auto bin = static_cast<std::size_t>(
          std::min<std::uint64_t>(latency / kNsPerUs, std::uint64_t{LoopStats::kLatencyBins - 1U}));
      ++stats_.wake_latency_us[bin];
      iterate(now);
      timer.advance(timing_.last_iteration_done_ns);
      stats_.overruns = timer.overruns();
      timing_.overruns = static_cast<std::uint32_t>(std::min<std::uint64_t>(stats_.overruns, 0xFFFF'FFFFU));
    }
  }
  node_->sendStandby();
  static_cast<void>(pthread_setname_np(pthread_self(), "auv_fw_exit"));
  finished_.store(true, std::memory_order_release);
}

}  // namespace auv::runtime
