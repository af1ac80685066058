// ControllerConfig.hpp — loads the NN controller's parameters (core::NnControllerParams, SPEC §2.1) from a
// TOML file such as config/controller/npsauv_paper.toml. Schema (every key is checked; unknown keys are
// errors; "opt" keys keep the NnParams.hpp default when absent):
//
//   mode          "nn" | "pd"                                   required
//   hidden_units  integer, must equal core::kNnHidden (60)       opt — guards against a file written for
//                                                                 another compile-time N_h
//   dt_s          (0, 0.1]   tuning-law Euler step [s]           opt
//   [gains]       kv = [6] > 0 [N s/m | N m s/rad], lambda = [6] > 0 [1/s]                  required
//                 inertia_scale = [6] > 0 [kg | kg m²] (opt, default 1 = the paper literally; see
//                 NnParams.hpp)
//   [tuning]      f_gain > 0, g_gain > 0, kappa >= 0                                         required
//   [robust]      kz >= 0, z_bound >= 0, weight_norm_limit >= 0 (opt, 0 = off)               required
//   [input_scale] eta_d_dot, eta_d_ddot, eta_d, eta_dot, eta: [6] each >= 0 (opt per block)  opt
//   [init]        v_range >= 0, w_range >= 0, seed integer in [0, 2^63−1]                   required
//
// Cross-check: in mode "nn", v_range = w_range = 0 is rejected (zero V̂ and Ŵ keep every hidden unit
// identical forever, SPEC §2.1).
#pragma once

#include <string>

#include "config/Loaded.hpp"
#include "config/TomlReader.hpp"
#include "core/nn/NnParams.hpp"

namespace auv::config {

/// Largest accepted tuning-law step [s] (a 10 Hz controller; the firmware runs at 1 kHz).
inline constexpr double kMaxControllerStep_s = 0.1;

/// Reads the schema above from `reader` (a document root, or e.g. a [controller] table of a scenario file)
/// into `out`, starting from whatever `out` holds (pass a default-constructed NnControllerParams), and
/// calls finish() on it. Errors go to the reader's error list.
void readControllerConfig(TomlReader& reader, core::NnControllerParams& out);

/// Parse + read + validate one file. Nothing partial: value is empty when any error was found.
[[nodiscard]] Loaded<core::NnControllerParams> loadController(const std::string& path);

}  // namespace auv::config
