// Schema.hpp — the configuration schema as Markdown, printed from the loaders' parameter tables
// (ParamTable.hpp), so the documentation cannot drift from what is checked. `auv_fw --print-schema` prints
// it; docs/config-schema.md is its committed output (a unit test compares them).
#pragma once

#include <ostream>

namespace auv::config {

/// One section per file kind (firmware, controller, thrusters, trajectory), one table per TOML table:
/// key, type, unit, range, default, meaning.
void printSchemaMarkdown(std::ostream& out);

}  // namespace auv::config
