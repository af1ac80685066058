// Scenario.hpp — one closed-loop experiment as a real config file (config/scenarios/*.toml): which vehicle,
// which firmware configuration runs on it (config/firmware/*.toml: the controller, its view of the thrusters,
// the trajectory, the safety and telemetry settings — the same file auv_fw reads), the plant's TRUE thruster
// file, plant and thruster-model settings, ocean current, sensor noise, the simulated operator console, run
// length and output. Paths are relative to the scenario file. Loaded and validated at start-up; every error
// names file, key and reason, and nothing runs on a bad scenario.
//
// The keys, types, units, ranges and defaults are the parameter tables in Scenario.cpp
// (config/ParamTable.hpp); unknown keys are errors. Checks between keys: transient_s and esc_fault.at_s <
// duration_s, speed_min_m_s ≤ speed_max_m_s, esc_fault.thruster < the plant's thruster count, the plant's and
// the firmware's thruster counts equal, and operator.arm_at_s (default 0.05 s) ≥ (boot_fresh_samples +
// 1)/rate_hz of the firmware file (after boot) and < duration_s. [esc_fault]: from at_s on that thruster
// produces no thrust and its ESC reports the fault in EscFeedback (sent at once and then every 10 ticks). The
// control period is the firmware file's (docs/configuration.md §3). [mismatch] (optional, docs/campaign.md
// §2): the plant's mass, inertia, added mass, damping, CG and per-thruster thrust gain differ from nominal;
// thrust_gain has exactly one entry per plant thruster. [[nav_glitch]] (optional, up to kMaxNavGlitches,
// docs/simulator.md): from start_s for duration_s the NavState sample the simulator SENDS is wrong (the
// plant is not touched): "jump" adds magnitude [m] to the north position x, "velocity" adds magnitude [m/s]
// to the surge velocity u, "freeze" repeats the sample of the window's first tick bit for bit while
// NavState.Tick advances (magnitude unused); start_s < duration_s.
#pragma once

#include <string>
#include <vector>

#include "config/ConfigError.hpp"
#include "config/FirmwareConfig.hpp"
#include "config/Loaded.hpp"
#include "config/ThrusterConfig.hpp"
#include "core/ControlCore.hpp"
#include "sim_host/env/OceanCurrent.hpp"
#include "sim_host/env/SensorNoise.hpp"
#include "sim_host/offline/PlantEnvelope.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/plant/PlantMismatch.hpp"
#include "sim_host/thruster/ThrusterModel.hpp"

namespace auv::sim {

/// A navigation glitch the simulator injects into the NavState it sends (see the file comment).
enum class NavGlitchKind : std::uint8_t {
  kJump,      //!< x + magnitude [m]: a position reset (DVL, GNSS)
  kFreeze,    //!< the window's first sample, repeated bit for bit with a live tick
  kVelocity,  //!< u + magnitude [m/s]: a velocity the position change does not confirm
};

struct NavGlitch {
  NavGlitchKind kind = NavGlitchKind::kJump;
  double start_s = 0.0;     //!< [s]
  double duration_s = 0.0;  //!< [s] > 0
  double magnitude = 0.0;   //!< [m] (jump) or [m/s] (velocity); unused by freeze
};

enum class ControllerKind : std::uint8_t {
  kNn,  //!< the paper's NN controller (firmware core, NN on)
  kPd,  //!< the firmware core with the NN off, same Kv and Λ
  kCt,  //!< computed torque with the exact plant model (simulator only)
};
[[nodiscard]] const char* controllerName(ControllerKind kind);

struct Scenario {
  std::string file;  //!< the scenario file itself
  std::string name;  //!< short name, used for output folders
  std::string description;
  VehicleKind vehicle = VehicleKind::kNpsAuv;
  NpsVariant variant = NpsVariant::kCorrected;  //!< NPS AUV only
  double duration_s = 0.0;                      //!< simulated time [s]
  double transient_s = 0.0;                     //!< metrics ignore t < transient_s [s]
  std::vector<ControllerKind> controllers;

  std::string firmware_file;          //!< resolved path of [scenario] firmware
  config::FirmwareConfig firmware{};  //!< the firmware configuration (as auv_fw loads it)
  core::CoreParams core{};            //!< = firmware.core: the controller's view (its thruster file included)

  std::string thrusters_file;                //!< resolved path of [scenario] thrusters: the PLANT's thrusters
  config::ThrusterConfig plant_thrusters{};  //!< true geometry and limits (B and the ESC bank of SimNode)

  int plant_substeps = 1;                             //!< RK4 steps per control period
  core::Vector6 initial_eta = core::Vector6::Zero();  //!< [m, rad]
  core::Vector6 initial_nu = core::Vector6::Zero();   //!< [m/s, rad/s]
  ThrusterDynamics thruster_dynamics = ThrusterDynamics::kFirstOrder;
  double thruster_time_constant_s = 0.1;
  double command_timeout_s = 0.1;
  bool current_enabled = false;
  OceanCurrentParams current{};
  SensorNoiseParams noise{};
  double csv_period_s = 0.02;  //!< one combined-CSV row every csv_period_s [s]
  PlantEnvelope envelope{};    //!< [envelope]: leaving it ends the run as diverged (PlantEnvelope.hpp)

  int esc_fault_thruster = -1;    //!< thruster that fails at esc_fault_at_s; −1 = none
  double esc_fault_at_s = 0.0;    //!< [s]
  bool esc_fault_silent = false;  //!< DroneCAN: the failed ESC stops reporting (else its error_count rises)

  /// [mismatch]: the simulated plant differs from the nominal model (identity by default; the controllers
  /// and the computed-torque model always use the nominal one). docs/campaign.md §2.
  PlantMismatch mismatch{};
  /// [mismatch] thrust_gain: thruster i gives thrust_gain[i] times its curve's thrust (1 beyond the count).
  core::ThrusterVector thrust_gain = core::ThrusterVector::Ones();

  /// [[nav_glitch]]: wrong navigation samples the simulator sends (none by default).
  static constexpr std::size_t kMaxNavGlitches = 16U;
  std::vector<NavGlitch> nav_glitches;

  bool operator_enabled = true;  //!< the simulator plays the operator console (EStopArm Disarm, then Arm)
  double arm_at_s = 0.05;        //!< time of the Arm frame [s]

  /// Control period = the firmware's loop period [s].
  [[nodiscard]] double dt() const { return core.controller.dt_s; }
  /// Tick of the Arm frame: round(arm_at_s / dt).
  [[nodiscard]] std::uint64_t armTick() const;
};

/// Parse, validate and load the scenario and the files it names. Nothing partial.
[[nodiscard]] config::Loaded<Scenario> loadScenario(const std::string& path);

}  // namespace auv::sim
