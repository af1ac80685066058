// ControllerConfig.hpp — loads the NN controller's parameters (core::NnControllerParams) from a TOML file
// such as config/controller/npsauv_paper.toml. The keys, types, units, ranges and defaults are the parameter
// tables in ControllerConfig.cpp, printed as docs/config-schema.md (`auv_fw --print-schema`); every key is
// checked and unknown keys are errors. Optional keys keep the core/nn/NnParams.hpp default when absent.
#pragma once

#include <ostream>
#include <string>

#include "config/Loaded.hpp"
#include "config/LoopPeriod.hpp"
#include "config/TomlReader.hpp"
#include "core/nn/NnParams.hpp"

namespace auv::config {

/// Largest accepted tuning-law step [s] (a 10 Hz loop, the slowest [loop] rate_hz).
inline constexpr double kMaxControllerStep_s = 0.1;

/// Reads the controller schema from `reader` (a document root, or a table of another file) into `out`,
/// starting from whatever `out` holds (pass a default-constructed NnControllerParams), and calls finish()
/// on it. Errors go to the reader's error list. `loop`: the firmware's loop period, which sets dt_s
/// (LoopPeriod.hpp); nullptr for a file read on its own.
void readControllerConfig(TomlReader& reader, core::NnControllerParams& out,
                          const LoopPeriod* loop = nullptr);

/// Parse + read + validate one file. Nothing partial: value is empty when any error was found.
[[nodiscard]] Loaded<core::NnControllerParams> loadController(const std::string& path,
                                                              const LoopPeriod* loop = nullptr);

/// The controller file's schema as Markdown sections (part of printSchemaMarkdown).
void printControllerSchema(std::ostream& out);

}  // namespace auv::config
