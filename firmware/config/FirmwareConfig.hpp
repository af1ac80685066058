// FirmwareConfig.hpp — everything auv_fw reads at start-up, from one TOML file (config/firmware/*.toml) and
// the controller, thruster and trajectory files it names (paths relative to it). The offline runner and the
// simulator's scenarios name the same file, so the controller that runs offline is the one that is flashed.
// Schema (every key checked, unknown keys are errors, "opt" keys keep the default shown):
//
//   [firmware]  name (string, required), controller, thrusters, trajectory (paths, required),
//               initial_eta = [6] (opt, zeros): reference rest pose until the first arming [m, rad]
//   [can]       interface (string, opt "vcan0", 1..15 characters)
//   [loop]      timing = "free_running" | "lock_step" (opt "free_running")
//               fifo_priority 0..99 (opt 80; 0 = no SCHED_FIFO), cpu −1..1023 (opt −1 = no pinning)
//               lock_step_poll_s (0, 0.1] (opt 0.001): longest wait for a frame in lock-step [s]
//   [safety]    nav_timeout_s, stall_timeout_s (0, 10] (opt 0.02, 0.005) [s]; boot_fresh_samples 0..10⁶ (opt
//   10)
//               lock_step_nav_timeout_s, lock_step_stall_timeout_s (0, 60] (opt 0.5, 0.5) [s]: the same
//               bounds in lock-step, where the peer (a simulator, possibly inside User-Mode Linux) sets the
//               pace
//   [telemetry] every 1..10⁶ (opt 20): one CSV row per N answered samples (lock-step) or iterations;
//               status_every 1..1000 (opt 10): ControllerStatus every N iterations
// The loop period is the controller's dt_s; controller, trajectory and allocation dt_s must be equal.
#pragma once

#include <string>

#include "app/ControllerNode.hpp"
#include "config/Loaded.hpp"
#include "core/ControlCore.hpp"

namespace auv::config {

enum class LoopTiming : std::uint8_t { kFreeRunning, kLockStep };

struct FirmwareConfig {
  std::string file;  //!< this file
  std::string name;
  std::string controller_file, thrusters_file, trajectory_file;  //!< resolved paths
  core::CoreParams core{};
  core::Vector6 initial_eta = core::Vector6::Zero();  //!< [m, rad]

  std::string can_interface = "vcan0";

  LoopTiming timing = LoopTiming::kFreeRunning;
  int fifo_priority = 80;
  int cpu = -1;
  double lock_step_poll_s = 0.001;

  double nav_timeout_s = 0.02;
  double stall_timeout_s = 0.005;
  std::uint32_t boot_fresh_samples = 10U;
  double lock_step_nav_timeout_s = 0.5;
  double lock_step_stall_timeout_s = 0.5;

  std::uint32_t telemetry_every = 20U;
  std::uint32_t status_every = 10U;

  /// Loop period = controller dt [s].
  [[nodiscard]] double periodS() const { return core.controller.dt_s; }
  /// The controller node's configuration for the given timing (lock-step uses the lock_step_* bounds).
  [[nodiscard]] app::ControllerNodeConfig nodeConfig(LoopTiming t) const;
};

/// Parse + validate the file and the files it names. Nothing partial; every error names file, key, reason.
[[nodiscard]] Loaded<FirmwareConfig> loadFirmware(const std::string& path);

}  // namespace auv::config
