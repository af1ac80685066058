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

/// Same for text already in memory; `source_name` is used as the file name in messages.
[[nodiscard]] std::optional<toml::table> parseTomlText(std::string_view text, const std::string& source_name,
                                                       std::vector<ConfigError>& errors);

}  // namespace auv::config
