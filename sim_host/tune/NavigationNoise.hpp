// NavigationNoise.hpp — the navigation error the gain design and the check of auv_tune assume, as the
// simulator models it (sim_host/env/SensorNoise.hpp): white per sample plus an optional first-order
// Gauss–Markov drift per state. Read from a scenario's [noise] table by ScenarioNoise.hpp.
#pragma once

#include "core/Types.hpp"

namespace auv::tune {

/// White σ per sample and the drift's stationary σ and correlation time, per state of η and ν.
struct NavigationNoise {
  core::Vector6 eta_sigma = core::Vector6::Zero();        //!< white σ per sample [m ×3, rad ×3]
  core::Vector6 nu_sigma = core::Vector6::Zero();         //!< white σ per sample [m/s ×3, rad/s ×3]
  core::Vector6 eta_drift_sigma = core::Vector6::Zero();  //!< stationary drift σ [m ×3, rad ×3]
  core::Vector6 eta_drift_tau_s = core::Vector6::Constant(30.0);  //!< its correlation time [s]
  core::Vector6 nu_drift_sigma = core::Vector6::Zero();           //!< [m/s ×3, rad/s ×3]
  core::Vector6 nu_drift_tau_s = core::Vector6::Constant(30.0);   //!< [s]
};

}  // namespace auv::tune
