// TrajectoryConfig.hpp — loads the reference generator's parameters (core::ReferenceParams, SPEC §2.2) from
// TOML (config/trajectories/*.toml). Schema (all keys checked, unknown keys are errors, poses are
// [x y z φ θ ψ] in [m m m rad rad rad], NED / ZYX Euler as in core/Kinematics):
//
//   mode    "hold" | "square_wave" | "waypoints"                       required
//   dt_s    (0, 0.1] generator step [s]                                opt
//   [filter]       bandwidth_rad_s = [6] > 0 (ω of ω³/(s+ω)³)         required
//   [hold]         eta = [6]                                           required when mode = "hold"
//   [square_wave]  amplitude = [6] >= 0, period_s = [6] > 0,
//                  phase_s = [6] (opt, 0), offset = [6] (opt, 0)       required when mode = "square_wave"
//   [waypoints]    loop = bool (opt, false)                            required when mode = "waypoints"
//     [[waypoints.point]]  1 … core::kMaxWaypoints entries: eta = [6], dwell_s > 0
//
// Sections of the other modes may be present too (they are validated, so switching mode is a one-line
// edit). Pitch targets must stay inside (−π/2, π/2), the ZYX Euler singularity: |θ| of hold.eta and of every
// waypoint, and |offset_θ| + amplitude_θ of the square wave (the filter does not overshoot its input).
#pragma once

#include <string>

#include "config/Loaded.hpp"
#include "config/TomlReader.hpp"
#include "core/reference/ReferenceParams.hpp"

namespace auv::config {

inline constexpr double kMaxReferenceStep_s = 0.1;  //!< largest accepted generator step [s]

/// Reads the schema above from `reader` into `out` (starting from its current values) and calls finish().
void readTrajectoryConfig(TomlReader& reader, core::ReferenceParams& out);

/// Parse + read + validate one file. Nothing partial: value is empty when any error was found.
[[nodiscard]] Loaded<core::ReferenceParams> loadTrajectory(const std::string& path);

}  // namespace auv::config
