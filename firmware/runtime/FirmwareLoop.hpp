// FirmwareLoop.hpp — auv_fw's loop thread body (docs/architecture.md §6.1): read → step → write, once per
// period, in one of two timing modes, with nothing in the loop that allocates, locks, logs or blocks (other
// than the pacing wait):
//   free-running  sleep to an absolute deadline (LoopTimer), run one ControllerNode iteration, supervise the
//                 link (CanPort::service), hand the telemetry row to the ring; late deadlines are skipped
//                 and counted as overruns.
//   lock-step     wait (bounded by poll_ns) until a frame is pending, then run one iteration: the navigation
//                 source sets the pace (deterministic HIL); the bounded wait keeps the supervisor looking at
//                 the clock when nothing arrives (peer gone → stale → zero thrust).
// The thread names itself "auv_fw_loop" once its own start-up is done and "auv_fw_exit" when the loop ends,
// so an allocation counter can attribute calls to the loop (tests/tools/alloc_count).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "app/ControllerNode.hpp"
#include "hal/CanPort.hpp"
#include "hal/Clock.hpp"
#include "runtime/SpscRing.hpp"
#include "telemetry/TelemetryRecord.hpp"

namespace auv::runtime {

/// 4096 rows ≈ 80 s of 50 Hz telemetry in flight; a full ring drops rows (counted), never waits.
using TelemetryRing = SpscRing<telemetry::TelemetryRecord, 4096>;

struct LoopOptions {
  bool lock_step = false;
  std::uint64_t period_ns = 1'000'000U;  //!< free-running period [ns] (controller dt)
  std::uint64_t poll_ns = 1'000'000U;    //!< lock-step: longest wait for a frame [ns]
  std::uint32_t telemetry_every = 20U;   //!< TelemetryRecord::selects()
  std::uint64_t end_ns = 0U;             //!< monotonic time to stop at [ns]; 0 = run until stop is set
};

struct LoopStats {
  static constexpr std::size_t kLatencyBins = 1001U;  //!< wake-up latency histogram, 1 µs bins, last = ≥ 1 ms
  std::uint64_t iterations = 0U;
  std::uint64_t overruns = 0U;               //!< free-running deadlines skipped
  std::uint64_t worst_step_ns = 0U;          //!< longest read→step→write [ns]
  std::uint64_t worst_wake_latency_ns = 0U;  //!< free-running: latest wake-up after its deadline [ns]
  std::uint64_t sleep_errors = 0U;           //!< clock_nanosleep failures (the loop then paces on the clock)
  std::uint64_t telemetry_pushed = 0U;
  std::uint64_t telemetry_dropped = 0U;                       //!< rows refused by a full ring
  std::uint32_t link_down_events = 0U;                        //!< link up → down transitions seen
  std::array<std::uint32_t, kLatencyBins> wake_latency_us{};  //!< free-running histogram
};

class FirmwareLoop {
 public:
  /// Nothing may dangle; ring may be null (no telemetry).
  FirmwareLoop(hal::CanPort& port, hal::Clock& clock, app::ControllerNode& node, TelemetryRing* ring,
               const LoopOptions& options);

  /// Runs until `stop` is set or options.end_ns is reached, then sends Standby zeros once. Loop thread only.
  void run(const std::atomic<bool>& stop);

  /// Read after the loop thread was joined.
  [[nodiscard]] const LoopStats& stats() const { return stats_; }

  /// Published by the loop for a non-real-time observer (any thread, lock-free): link state, link-down
  /// events, supervisor state (wire value) and whether run() has returned.
  [[nodiscard]] bool linkUp() const { return link_up_pub_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint32_t linkDownEvents() const {
    return link_down_pub_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint8_t state() const { return state_pub_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool finished() const { return finished_.load(std::memory_order_acquire); }
  /// The loop's heartbeat: its iteration count (mod 2^32), published with a relaxed store per iteration (no
  /// system call). The main thread pings the systemd watchdog only while it moves (docs/packaging.md).
  [[nodiscard]] std::uint32_t heartbeat() const { return heartbeat_pub_.load(std::memory_order_relaxed); }

 private:
  void iterate(std::uint64_t now_ns);

  hal::CanPort* port_;
  hal::Clock* clock_;
  app::ControllerNode* node_;
  TelemetryRing* ring_;
  LoopOptions options_;
  app::LoopTiming timing_{};
  bool link_was_up_ = false;
  LoopStats stats_{};
  std::atomic<bool> link_up_pub_{false};
  std::atomic<std::uint32_t> link_down_pub_{0U};
  std::atomic<std::uint8_t> state_pub_{0U};
  std::atomic<bool> finished_{false};
  std::atomic<std::uint32_t> heartbeat_pub_{0U};
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
};

}  // namespace auv::runtime
