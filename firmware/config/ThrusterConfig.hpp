// ThrusterConfig.hpp — a vehicle's thrusters as loaded from TOML (config/vehicles/*_thrusters.toml):
// geometry and limits (core::ThrusterLayout), allocation settings (core::AllocationParams) and the names
// used in logs. The keys, types, units, ranges and defaults are the parameter tables in ThrusterConfig.cpp,
// printed as docs/config-schema.md (`auv_fw --print-schema`); unknown keys are errors, indices 0-based.
// Cross-check: the effectiveness matrix B = [d_i; r_i × d_i] (core/allocation/ThrusterEffectiveness) must
// have rank 6, else error on key "thruster": "effectiveness matrix has rank k < 6 …".
#pragma once

#include <array>
#include <ostream>
#include <string>

#include "config/Loaded.hpp"
#include "config/LoopPeriod.hpp"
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

/// Reads the thruster schema from `reader` into `out` (starting from its current values; pass a default
/// ThrusterConfig) and calls finish() on it. Includes the rank check. `loop`: the firmware's loop period,
/// which sets allocation.dt_s (LoopPeriod.hpp); nullptr for a file read on its own.
void readThrusterConfig(TomlReader& reader, ThrusterConfig& out, const LoopPeriod* loop = nullptr);

/// Parse + read + validate one file. Nothing partial: value is empty when any error was found.
[[nodiscard]] Loaded<ThrusterConfig> loadThrusters(const std::string& path, const LoopPeriod* loop = nullptr);

/// The thruster file's schema as Markdown sections (part of printSchemaMarkdown).
void printThrusterSchema(std::ostream& out);

}  // namespace auv::config
