// TuneTestSupport.hpp — the design inputs of the shipped vehicles, built from the repository's files the way
// auv_tune builds them (sim_host/tools/auv_tune.cpp), for the tests of sim_host/tune.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

#include "config/ThrusterConfig.hpp"
#include "sim_host/plant/BlueRov2Heavy.hpp"
#include "sim_host/plant/NpsAuvWrench.hpp"
#include "sim_host/tune/GainDesign.hpp"
#include "sim_host/tune/ScenarioNoise.hpp"

namespace auv::tune::test {

inline std::string configPath(const std::string& relative) {
  return std::string(AUV_CONFIG_DIR) + "/" + relative;
}

/// Thrusters of `thruster_file` (under config/), inertia of the vehicle, no noise, the given lag.
inline DesignInputs vehicleInputs(bool nps, const std::string& thruster_file, double lag_s) {
  DesignInputs in;
  in.inertia = nps ? core::Vector6(sim::NpsAuvWrench{}.massMatrix().diagonal())
                   : core::Vector6(sim::BlueRov2Heavy{}.massMatrix().diagonal());
  const config::Loaded<config::ThrusterConfig> t = config::loadThrusters(configPath(thruster_file));
  EXPECT_TRUE(t.ok()) << config::formatErrors(t.errors);
  if (t.ok()) {
    in.layout = t.value->layout;
    in.allocation_weights = t.value->allocation.weights;
    in.dt_s = t.value->allocation.dt_s;
    for (int j = 0; j < in.layout.count; ++j) {
      in.thruster_names.push_back(t.value->names[static_cast<std::size_t>(j)]);
    }
  }
  in.lag_s = lag_s;
  return in;
}

/// The NPS AUV II at lag T with the noise of config/scenarios/npsauv_paper_current_noise.toml.
inline DesignInputs npsWithPaperNoise(double lag_s) {
  DesignInputs in = vehicleInputs(true, "vehicles/npsauv_thrusters.toml", lag_s);
  std::vector<config::ConfigError> errors;
  readScenarioNoise(configPath("scenarios/npsauv_paper_current_noise.toml"), in.noise, errors);
  EXPECT_TRUE(errors.empty()) << config::formatErrors(errors);
  return in;
}

/// The NPS AUV II at lag T with the noise of config/scenarios/npsauv_vehicle_current_noise.toml (white and
/// drift), the scenario of config/controller/npsauv_vehicle.toml.
inline DesignInputs npsWithVehicleNoise(double lag_s) {
  DesignInputs in = vehicleInputs(true, "vehicles/npsauv_thrusters.toml", lag_s);
  std::vector<config::ConfigError> errors;
  readScenarioNoise(configPath("scenarios/npsauv_vehicle_current_noise.toml"), in.noise, errors);
  EXPECT_TRUE(errors.empty()) << config::formatErrors(errors);
  return in;
}

/// The vehicle of `in` as auv_tune check sees it.
inline VehicleLoop vehicleLoopOf(const DesignInputs& in) {
  VehicleLoop v;
  v.inertia = in.inertia;
  v.layout = in.layout;
  v.thruster_names = in.thruster_names;
  v.dt_s = in.dt_s;
  v.lag_s = in.lag_s;
  v.noise = in.noise;
  v.min_phase_margin_deg = in.rules.min_phase_margin_deg;
  EXPECT_EQ(allocatorPseudoInverse(in.layout, in.allocation_weights, v.pinv), core::kDof);
  return v;
}

}  // namespace auv::tune::test
