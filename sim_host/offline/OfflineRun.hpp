// OfflineRun.hpp — one controller on one scenario, core and plant in one process, faster than real time,
// with every measurement and command crossing the same CAN codec as on the vehicle (in-process bus):
// tick k: SimNode.publish → bus → ControllerNode.service → bus → SimNode.receive → SimNode.advance.
#pragma once

#include <string>

#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "sim_host/offline/RunRecorder.hpp"
#include "sim_host/offline/Scenario.hpp"

namespace auv::sim {

struct OfflineRunResult {
  bool ok = false;
  std::string error;            //!< why it did not run
  RunMetrics metrics{};
  double wall_s = 0.0;          //!< wall-clock time of the loop [s]
  double realtime_factor = 0.0; //!< simulated seconds per wall-clock second
  std::uint64_t ticks = 0U;
  std::uint32_t nav_rejects = 0U;  //!< NavState frames the controller rejected (must be 0 offline)
  std::uint32_t cmd_rejects = 0U;  //!< ThrusterCmd frames the simulator rejected (must be 0 offline)
};

class SimNode;

/// One lock-step offline tick k at now_ns: SimNode.publish → bus → ControllerNode.service → bus →
/// SimNode.receive → SimNode.advance. Returns the controller's output, or nullptr if the law did not run.
/// The one definition of the tick order, shared by runOffline and the whole-tick benchmark. O(1).
const core::CoreOutput* offlineTick(hal::InProcessBus& bus, SimNode& sim, app::ControllerNode& node,
                                    std::uint64_t k, std::uint64_t now_ns);

/// Runs `kind` on `scenario`; writes the CSV to csv_path unless it is empty.
[[nodiscard]] OfflineRunResult runOffline(const Scenario& scenario, ControllerKind kind, const std::string& csv_path);

}  // namespace auv::sim
