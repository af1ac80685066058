// TomlFile.hpp — parse a TOML file (or text) into a toml++ table, turning syntax errors and unreadable
// files into ConfigErrors with line and column. Start-up code only (heap, file system, exceptions inside).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "config/ConfigError.hpp"

namespace auv::config {

/// The parsed document, or nothing and one error appended to `errors`: "cannot read file" or
/// "TOML syntax error at line L, column C: <parser message>".
[[nodiscard]] std::optional<toml::table> parseTomlFile(const std::string& path,
                                                       std::vector<ConfigError>& errors);

/// Longest chain of included files (the file itself counts as the first).
inline constexpr int kMaxIncludeDepth = 4;

/// parseTomlFile, then the file's top-level `include = "<path>"` (relative to the including file) is
/// parsed the same way (so includes nest, up to kMaxIncludeDepth files; a cycle is an error) and the
/// including file is laid over it: a key of the including file replaces the same key of the included one,
/// tables merge key by key, an array (also an array of tables) is replaced as a whole. The `include` key is
/// removed from the result. Every node keeps the file it came from (TomlReader::sourceOf), so errors name the
/// file and line where a value was written. Rules and examples: docs/configuration.md.
[[nodiscard]] std::optional<toml::table> parseTomlFileWithIncludes(const std::string& path,
                                                                   std::vector<ConfigError>& errors);

/// Same for text already in memory; `source_name` is used as the file name in messages.
[[nodiscard]] std::optional<toml::table> parseTomlText(std::string_view text, const std::string& source_name,
                                                       std::vector<ConfigError>& errors);

}  // namespace auv::config
