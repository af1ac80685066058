// SimLoop.hpp — auv_sim's run loop: the plant (SimNode) on a CAN bus against a separately running
// controller (auv_fw), in one of two modes (docs/simulator.md §6):
//   lock-step  publish tick k → wait for the ThrusterCmd answering k → apply → advance → k + 1. No answer
//              within answer_timeout_ns → NavState k is sent again (same sample, new alive counter; counted
//              as a resend). No answer at all for give_up_ns → the run ends (kGaveUp). Wall-clock pacing
//              does not enter the plant, so the run is the offline run of the same scenario, bit for bit.
//   real time  absolute deadlines every dt on the monotonic clock: at deadline k+1 the newest fresh command
//              is applied and tick k integrated, then NavState k+1 goes out (one period for the controller
//              to answer, as on a vehicle). A late wake-up is counted (late_ticks); no tick is skipped.
// Before tick 0 the loop waits (up to peer_wait_ns) until the controller is on the bus (any ThrusterCmd or
// ControllerStatus frame), so the operator's Disarm at tick 0 and NavState 0 are not sent into the void;
// then it starts at once, while the controller is between two of its own sends.
// Stop: the caller's flag (set from a signal handler) is checked every tick and every wait.
// What lock-step needs from the controller: every ThrusterCmd with NavTick k is its answer to NavState k.
// A controller that, before it has answered any sample, sends Standby frames with NavTick 0 makes the
// answer to tick 0 ambiguous: the start-up drain narrows that window but cannot close it (if such a frame
// is taken for the answer, NavState 1 follows early and the controller may read 0 and 1 in one iteration).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "hal/CanPort.hpp"
#include "hal/Clock.hpp"
#include "sim_host/offline/PlantCsv.hpp"
#include "sim_host/offline/SimNode.hpp"

namespace auv::sim {

enum class SimMode : std::uint8_t { kLockStep, kRealtime };
[[nodiscard]] const char* simModeName(SimMode mode);

enum class SimLoopEnd : std::uint8_t {
  kCompleted,  //!< every tick of the run length was simulated
  kStopped,    //!< the stop flag was raised (SIGINT/SIGTERM)
  kGaveUp,     //!< lock-step: the controller did not answer for give_up_ns
  kNoPeer,     //!< no controller frame within peer_wait_ns before tick 0
  kDiverged,   //!< the plant left the scenario's envelope (PlantEnvelope.hpp); the run stopped there
};
[[nodiscard]] const char* simLoopEndName(SimLoopEnd end);

struct SimLoopOptions {
  SimMode mode = SimMode::kLockStep;
  std::uint64_t ticks = 0U;                        //!< run length [ticks]
  std::uint64_t answer_timeout_ns = 100'000'000U;  //!< lock-step: resend NavState after this [ns] (100 ms)
  std::uint64_t give_up_ns = 5'000'000'000U;       //!< lock-step: end after this long without an answer [ns]
  std::uint64_t peer_wait_ns = 5'000'000'000U;     //!< wait for the controller before tick 0 [ns]; 0 = don't
};

/// What auv_sim reports (its summary file, `key=value` per line; keys in formatSummary).
struct SimLoopSummary {
  SimMode mode = SimMode::kLockStep;
  SimLoopEnd end = SimLoopEnd::kCompleted;
  std::uint64_t ticks = 0U;       //!< ticks simulated (integrated)
  std::uint64_t resends = 0U;     //!< NavState resends after an answer timeout
  std::uint64_t late_ticks = 0U;  //!< real time: deadlines already past on wake-up
  protocol::RxCounters cmd{};     //!< ThrusterCmd receive counters
  SimNodeStats node{};
  bool dronecan = false;                 //!< the simulated ESCs speak DroneCAN
  protocol::dronecan::RxCounters raw{};  //!< DroneCAN RawCommand receive counters (zeros with ThrusterCmd)
  std::uint32_t operator_frames = 0U;
  std::uint64_t plant_rows = 0U;
  double wall_s = 0.0;      //!< wall-clock duration of the run (tick 0 to end) [s]
  Divergence divergence{};  //!< where and why, when end == kDiverged
};

/// The summary file's text: one `key=value` per line. Contract keys: ticks, resends, cmd_accepted,
/// cmd_bad_length, cmd_bad_crc, cmd_counter_jump, cmd_out_of_range, commands_applied, standby_commands,
/// rx_unknown_id, tx_would_block, tx_errors; plus mode, end, late_ticks, cmd_stale, ignored_commands,
/// status_frames, nav_sent, nav_out_of_range (NavState samples sent with the out-of-range marker,
/// SimNode.hpp), esc_feedback_sent, operator_frames, plant_rows, wall_s; and with DroneCAN ESCs
/// esc_protocol=dronecan, raw_commands, raw_applied, raw_rejected, esc_status_sent; and when the run
/// diverged, diverged_t_s, diverged_reason, diverged_eta, diverged_nu.
[[nodiscard]] std::string formatSummary(const SimLoopSummary& s);

class SimLoop {
 public:
  /// Nothing may dangle; csv may be null (no plant CSV).
  /// The loop waits on, and services, the simulator's own port (SimNode::port()).
  SimLoop(SimNode& sim, hal::Clock& clock, PlantCsv* csv, const SimLoopOptions& options);

  /// Runs until the run length, the stop flag, a give-up or no peer. Call once.
  SimLoopEnd run(const std::atomic<bool>& stop);
  [[nodiscard]] SimLoopSummary summary() const;

 private:
  bool waitForPeer(const std::atomic<bool>& stop);
  SimLoopEnd runLockStep(const std::atomic<bool>& stop);
  SimLoopEnd runRealtime(const std::atomic<bool>& stop);
  void finishTick(std::uint64_t k);

  SimNode* sim_;
  hal::Clock* clock_;
  hal::CanPort* port_;
  PlantCsv* csv_;
  SimLoopOptions options_;
  SimLoopEnd end_ = SimLoopEnd::kCompleted;
  std::uint64_t ticks_ = 0U;
  std::uint64_t late_ticks_ = 0U;
  std::uint64_t start_ns_ = 0U;
  std::uint64_t end_ns_ = 0U;
};

}  // namespace auv::sim
