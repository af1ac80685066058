// ThrusterConfig.hpp — a vehicle's thrusters as loaded from TOML (config/vehicles/*_thrusters.toml):
// geometry and limits (core::ThrusterLayout), allocation settings (core::AllocationParams) and the names
// used in logs. Schema (all keys checked, unknown keys are errors, indices 0-based):
//
//   [[thruster]]  1 … core::kMaxThrusters entries, each:
//     name                  non-empty string, unique                      required
//     position_m            [x, y, z] body FRD about CO [m]               required
//     direction             [x, y, z] unit vector (|d| = 1 within 1e-6; not normalised for you — a
//                           non-unit direction is rejected as a probable typo), thrust for a positive
//                           command                                       required
//     direction_sign        +1 or −1 (propeller handedness / wiring)     required
//     max_forward_thrust_n  > 0 [N]                                       required
//     max_reverse_thrust_n  > 0 [N]                                       required
//     deadband_command      [0, 1) [-]                                    required
//     rate_limit_n_per_s    >= 0 [N/s], 0 = unlimited                     required
//     curve                 "quadratic" | "t200"                          required
//   [allocation]                                                          opt
//     weights               [count] > 0 (cost Σ w_i f_i²), default all 1  opt
//     max_redistribution_iterations  1 … kMaxThrusters                    opt
//     dt_s                  (0, 0.1] [s]                                  opt
//     characteristic_length_m  >= 0 [m], lever arm of the wrench-direction metric; 0 = RMS lever arm  opt
//
// Cross-check: the effectiveness matrix B = [d_i; r_i × d_i] (core/allocation/ThrusterEffectiveness) must
// have rank 6, else error on key "thruster": "effectiveness matrix has rank k < 6 …".
#pragma once

#include <array>
#include <string>

#include "config/Loaded.hpp"
#include "config/TomlReader.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::config {

struct ThrusterConfig {
  core::ThrusterLayout layout{};
  core::AllocationParams allocation{};
  std::array<std::string, core::kMaxThrusters> names{};  //!< thruster[i].name; "" for unused slots
};

/// Largest accepted allocation step [s].
inline constexpr double kMaxAllocationStep_s = 0.1;

/// Reads the schema above from `reader` into `out` (starting from its current values; pass a default
/// ThrusterConfig) and calls finish() on it. Includes the rank check.
void readThrusterConfig(TomlReader& reader, ThrusterConfig& out);

/// Parse + read + validate one file. Nothing partial: value is empty when any error was found.
[[nodiscard]] Loaded<ThrusterConfig> loadThrusters(const std::string& path);

}  // namespace auv::config
