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

}  // namespace auv::tune::test
