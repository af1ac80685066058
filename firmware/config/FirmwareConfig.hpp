// FirmwareConfig.hpp — everything auv_fw reads at start-up, from one TOML file (config/firmware/*.toml) and
// the controller, thruster and trajectory files it names (paths relative to the file that names them). The
// offline runner and the simulator's scenarios name the same file, so the controller that runs offline is
// the one that is flashed. The keys, types, units, ranges and defaults are the parameter tables in
// FirmwareConfig.cpp, printed as docs/config-schema.md (`auv_fw --print-schema`); every key is checked and
// unknown keys are errors. A firmware file may include another one (`include = "…"`, TomlFile.hpp), and
// [loop] rate_hz is the only statement of the loop rate: the controller's, trajectory's and allocation's
// dt_s are 1/rate_hz (LoopPeriod.hpp). How the files fit together: docs/configuration.md.
#pragma once

#include <ostream>
#include <string>

#include "app/ControllerNode.hpp"
#include "app/EscProtocolConfig.hpp"
#include "config/Loaded.hpp"
#include "core/ControlCore.hpp"

namespace auv::config {

enum class LoopTiming : std::uint8_t { kFreeRunning, kLockStep };

/// Accepted [loop] rate_hz [Hz]: from the slowest step the controller, trajectory and allocation accept
/// (0.1 s) to 10 kHz.
inline constexpr int kMinLoopRate_hz = 10;
inline constexpr int kMaxLoopRate_hz = 10'000;

struct FirmwareConfig {
  std::string file;  //!< this file
  std::string name;
  std::string controller_file, thrusters_file, trajectory_file;  //!< resolved paths
  core::CoreParams core{};
  core::Vector6 initial_eta = core::Vector6::Zero();  //!< [m, rad]

  std::string can_interface = "vcan0";
  /// [can] esc_protocol and the [dronecan] table, checked (ranges, one array entry per thruster, node IDs,
  /// the bus budget of protocol/DroneCanBusLoad.hpp). esc.dronecan keeps its defaults with "auv"; its
  /// arrays hold one entry per thruster in slots 0 … thrusters − 1 (the rest keep their defaults).
  app::EscOutputConfig esc{};

  int rate_hz = 0;  //!< [loop] rate_hz, required [Hz]
  LoopTiming timing = LoopTiming::kFreeRunning;
  int fifo_priority = 80;
  int cpu = -1;
  double lock_step_poll_s = 0.001;

  double nav_timeout_s = 0.02;
  double stall_timeout_s = 0.005;
  std::uint32_t boot_fresh_samples = 10U;
  double lock_step_nav_timeout_s = 0.5;
  double lock_step_stall_timeout_s = 0.5;

  /// [envelope] (optional): bounds on the accepted navigation sample (app::VehicleEnvelope). An absent
  /// key leaves its bound unchecked, an absent table leaves the envelope off (the supervisor then behaves
  /// exactly as before the table existed). Outside: fault when armed, arming refused (kReasonEnvelope).
  app::VehicleEnvelope envelope{};

  /// [navigation] (optional): the navigation plausibility gate (app::NavGateConfig, app/NavPlausibility.hpp).
  /// An absent key leaves its rule unchecked, an absent table leaves the gate off (the node then behaves
  /// exactly as before the table existed).
  app::NavGateConfig nav_gate{};

  std::uint32_t telemetry_every = 20U;
  std::uint32_t status_every = 10U;

  /// Loop period = 1/rate_hz = controller dt [s].
  [[nodiscard]] double periodS() const { return core.controller.dt_s; }
  /// The controller node's configuration for the given timing (lock-step uses the lock_step_* bounds).
  [[nodiscard]] app::ControllerNodeConfig nodeConfig(LoopTiming t) const;
};

/// Parse + validate the file and the files it names. Nothing partial; every error names file, key, reason.
[[nodiscard]] Loaded<FirmwareConfig> loadFirmware(const std::string& path);

/// The firmware file's schema as Markdown sections (part of printSchemaMarkdown).
void printFirmwareSchema(std::ostream& out);

}  // namespace auv::config
