// OfflineRun.hpp — one controller on one scenario, firmware node and plant in one process, faster than real
// time, with every frame crossing the same CAN codec as on the vehicle (in-process bus) and the controller
// node configured exactly as auv_fw in lock-step (scenario.firmware.nodeConfig(kLockStep)):
// tick k: SimNode.publish (operator, EscFeedback, NavState k) → bus → ControllerNode.tick → bus →
// SimNode.receive (the answer to k) → SimNode.advance. The law steps only once the node is armed (the
// scenario's operator sends Disarm at tick 0 and Arm at its arm tick).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "sim_host/offline/PlantEnvelope.hpp"
#include "sim_host/offline/RunRecorder.hpp"
#include "sim_host/offline/Scenario.hpp"

namespace auv::sim {

/// What a run writes; an empty path writes nothing.
struct OfflineOutputs {
  std::string combined_csv;  //!< RunRecorder: every signal, decimated to scenario.csv_period_s
  std::string fw_csv;        //!< telemetry::TelemetryCsv (the firmware's telemetry, as auv_fw writes it)
  std::string plant_csv;     //!< PlantCsv (as auv_sim writes it)
  double window_s = 0.0;     //!< > 0: also RunMetrics::windows, one per window_s after the transient [s]
};

struct OfflineRunResult {
  static constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();

  bool ok = false;
  std::string error;  //!< why it did not run
  RunMetrics metrics{};
  double wall_s = 0.0;           //!< wall-clock time of the loop [s]
  double realtime_factor = 0.0;  //!< simulated seconds per wall-clock second
  std::uint64_t ticks = 0U;
  std::uint32_t nav_rejects = 0U;  //!< NavState frames the controller rejected (must be 0 offline)
  std::uint32_t cmd_rejects = 0U;  //!< ThrusterCmd frames the simulator rejected (must be 0 offline)
  /// Ticks whose NavState the simulator sent with the out-of-range marker (SimNodeStats::nav_out_of_range)
  std::uint64_t nav_out_of_range_sent = 0U;
  std::uint64_t unanswered_ticks = 0U;     //!< ticks whose NavState got no ThrusterCmd (must be 0 offline)
  std::uint64_t law_steps = 0U;            //!< ticks the law stepped
  std::uint64_t first_step_tick = kNever;  //!< first tick the law stepped (the arm tick), kNever if none
  /// max |command| sent by the node or applied by the plant before first_step_tick [-1, 1]
  double max_abs_cmd_before_arm = 0.0;
  std::uint64_t node_fault_ticks = 0U;  //!< ticks the controller node reported state fault
  app::SupervisorState final_state = app::SupervisorState::kBoot;
  std::uint64_t plant_rows = 0U;  //!< rows written to plant_csv
  /// The plant left the scenario's envelope (PlantEnvelope.hpp): the run stopped after that tick, `ticks`
  /// counts the ticks simulated, and the metrics cover only them (reported as "diverged", not as figures).
  Divergence divergence{};
};

class SimNode;

/// The outcome of one offline tick.
struct OfflineTick {
  const app::NodeTelemetry& node;  //!< the controller node's record of this tick (output valid if stepped)
  bool answered;                   //!< the simulator received and applied the answer to NavState k
};

/// One lock-step offline tick k at now_ns: SimNode.publish → bus → ControllerNode.tick → bus →
/// SimNode.receive → SimNode.advance. The one definition of the tick order, shared by runOffline and the
/// whole-tick benchmark. O(1).
OfflineTick offlineTick(hal::InProcessBus& bus, SimNode& sim, app::ControllerNode& node, std::uint64_t k,
                        std::uint64_t now_ns);

/// Runs `kind` on `scenario` and writes the outputs that have a path.
[[nodiscard]] OfflineRunResult runOffline(const Scenario& scenario, ControllerKind kind,
                                          const OfflineOutputs& out);
/// Same, writing only the combined CSV (csv_path may be empty).
[[nodiscard]] OfflineRunResult runOffline(const Scenario& scenario, ControllerKind kind,
                                          const std::string& csv_path);

}  // namespace auv::sim
