// TrajectoryConfig.hpp — loads the reference generator's parameters (core::ReferenceParams) from TOML
// (config/trajectories/*.toml). The keys, types, units, ranges and defaults are the parameter tables in
// TrajectoryConfig.cpp, printed as docs/config-schema.md (`auv_fw --print-schema`); unknown keys are errors.
// Poses are [x y z φ θ ψ] in [m m m rad rad rad], NED / ZYX Euler as in core/Kinematics. The section of the
// selected mode is required; sections of the other modes may be present too (they are validated, so
// switching mode is a one-line edit). Pitch targets must stay inside (−π/2, π/2), the ZYX Euler singularity:
// |θ| of hold.eta and of every waypoint, and |offset_θ| + amplitude_θ of the square wave (the filter does
// not overshoot its input).
#pragma once

#include <ostream>
#include <string>

#include "config/Loaded.hpp"
#include "config/LoopPeriod.hpp"
#include "config/TomlReader.hpp"
#include "core/reference/ReferenceParams.hpp"

namespace auv::config {

inline constexpr double kMaxReferenceStep_s = 0.1;  //!< largest accepted generator step [s]

/// Reads the trajectory schema from `reader` into `out` (starting from its current values) and calls
/// finish(). `loop`: the firmware's loop period, which sets dt_s (LoopPeriod.hpp); nullptr on its own.
void readTrajectoryConfig(TomlReader& reader, core::ReferenceParams& out, const LoopPeriod* loop = nullptr);

/// Parse + read + validate one file. Nothing partial: value is empty when any error was found.
[[nodiscard]] Loaded<core::ReferenceParams> loadTrajectory(const std::string& path,
                                                           const LoopPeriod* loop = nullptr);

/// The trajectory file's schema as Markdown sections (part of printSchemaMarkdown).
void printTrajectorySchema(std::ostream& out);

}  // namespace auv::config
