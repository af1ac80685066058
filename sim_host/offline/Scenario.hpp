// Scenario.hpp — one closed-loop experiment as a real config file (config/scenarios/*.toml): which vehicle,
// which controller/thruster/trajectory files (paths relative to the scenario file), plant and thruster-model
// settings, ocean current, sensor noise, run length and output. Loaded and validated at start-up; every
// error names file, key and reason, and nothing runs on a bad scenario.
#pragma once

#include <string>
#include <vector>

#include "config/ConfigError.hpp"
#include "config/Loaded.hpp"
#include "config/ThrusterConfig.hpp"
#include "core/ControlCore.hpp"
#include "sim_host/env/OceanCurrent.hpp"
#include "sim_host/env/SensorNoise.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/thruster/ThrusterModel.hpp"

namespace auv::sim {

enum class ControllerKind : std::uint8_t {
  kNn,  //!< the paper's NN controller (firmware core, NN on)
  kPd,  //!< the firmware core with the NN off, same Kv and Λ
  kCt,  //!< computed torque with the exact plant model (simulator only)
};
[[nodiscard]] const char* controllerName(ControllerKind kind);

struct Scenario {
  std::string file;         //!< the scenario file itself
  std::string name;         //!< short name, used for output folders
  std::string description;
  VehicleKind vehicle = VehicleKind::kNpsAuv;
  NpsVariant variant = NpsVariant::kCorrected;  //!< NPS AUV only
  double duration_s = 0.0;     //!< simulated time [s]
  double transient_s = 0.0;    //!< metrics ignore t < transient_s [s]
  std::vector<ControllerKind> controllers;

  core::CoreParams core{};            //!< controller + trajectory + thrusters + allocation
  std::string controller_file, thrusters_file, trajectory_file;

  int plant_substeps = 1;                               //!< RK4 steps per control period
  core::Vector6 initial_eta = core::Vector6::Zero();    //!< [m, rad]
  core::Vector6 initial_nu = core::Vector6::Zero();     //!< [m/s, rad/s]
  ThrusterDynamics thruster_dynamics = ThrusterDynamics::kFirstOrder;
  double thruster_time_constant_s = 0.1;
  double command_timeout_s = 0.1;
  bool current_enabled = false;
  OceanCurrentParams current{};
  SensorNoiseParams noise{};
  double csv_period_s = 0.02;   //!< one CSV row every csv_period_s [s]
  double nav_timeout_s = 0.02;  //!< controller side: older navigation data is stale [s]
};

/// Parse, validate and load the scenario and the files it names. Nothing partial.
[[nodiscard]] config::Loaded<Scenario> loadScenario(const std::string& path);

}  // namespace auv::sim
