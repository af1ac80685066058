// CheckReport.hpp — the text auv_tune check prints for a ControllerCheck (docs/gain-design.md §5): a header
// with the inputs, then per DOF K_P, ω_c, ω_I and one PASS/FAIL line per rule with its number (NN and PD
// phase margins against the budget, the hard bound T_b·(Λ + ω_I) < 1, rule 4), then rule 5 per thruster
// (rate and range) and the verdict. Deterministic; numbers in the form of TidyNumber.hpp.
#pragma once

#include <string>

#include "core/nn/NnParams.hpp"
#include "sim_host/tune/ControllerCheck.hpp"

namespace auv::tune {

/// Where the inputs came from, for the header (written as given).
struct CheckProvenance {
  std::string controller_file;  //!< e.g. "config/controller/npsauv_vehicle.toml"
  std::string vehicle;          //!< e.g. "npsauv"
  std::string thrusters_file;
  std::string noise_source;  //!< e.g. "[noise] of config/scenarios/….toml"
};

/// The report; the last line is "result: PASS …" or "result: FAIL …".
[[nodiscard]] std::string checkReport(const ControllerCheck& check, const core::NnControllerParams& p,
                                      const VehicleLoop& vehicle, const CheckProvenance& source);

}  // namespace auv::tune
