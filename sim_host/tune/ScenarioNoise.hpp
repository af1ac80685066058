// ScenarioNoise.hpp — reads the navigation noise of a scenario file's [noise] table (white σ_η, σ_ν per
// sample and the Gauss–Markov drift; keys as sim_host/offline/Scenario.cpp reads them) for the gain design
// (GainDesign.hpp). Only these keys are read and checked; the rest of the scenario is auv_offline's to
// validate. Start-up code: file system, heap.
#pragma once

#include <string>
#include <vector>

#include "config/ConfigError.hpp"
#include "sim_host/tune/GainDesign.hpp"

namespace auv::tune {

/// Fills `noise` from `path`'s [noise] (keys absent keep their value); problems (unreadable file, syntax,
/// no [noise], a negative σ, a non-positive τ) are appended to `errors` with file, key and reason.
void readScenarioNoise(const std::string& path, NavigationNoise& noise,
                       std::vector<config::ConfigError>& errors);

}  // namespace auv::tune
