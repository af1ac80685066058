// ControllerToml.hpp — writes a GainDesign as a controller file in the format of config/controller/*.toml
// (keys and ranges: docs/config-schema.md, firmware/config/ControllerConfig.cpp), every key with the reason
// for its value as a comment, and the design chain (K_P, ω_c, ω_I, φ_m for NN and PD, the noise check per
// thruster group) in the header. Deterministic: the same design gives the same text (no date, no
// environment); numbers in the tidy form of TidyNumber.hpp.
#pragma once

#include <string>

#include "sim_host/tune/GainDesign.hpp"

namespace auv::tune {

/// Where the inputs came from, for the header (written as given).
struct DesignProvenance {
  std::string vehicle;         //!< e.g. "npsauv"
  std::string thrusters_file;  //!< e.g. "config/vehicles/npsauv_thrusters.toml"
  std::string noise_source;    //!< e.g. "[noise] of config/scenarios/….toml" or "--eta-sigma/--nu-sigma"
  std::string command;         //!< the auv_tune command line that reproduces the file
};

/// The complete controller TOML (mode "nn") for `design`, made from `in`.
[[nodiscard]] std::string controllerToml(const GainDesign& design, const DesignInputs& in,
                                         const DesignProvenance& source);

}  // namespace auv::tune
