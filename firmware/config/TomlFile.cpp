// TomlFile.cpp — TOML parsing with errors reported as ConfigError (file, no key, reason with line).
#include "config/TomlFile.hpp"

#include <fstream>
#include <sstream>
#include <utility>

namespace auv::config {
namespace {

ConfigError syntaxError(const std::string& source_name, const toml::parse_error& e) {
  const toml::source_region& where = e.source();
  std::string reason = "TOML syntax error at line " + std::to_string(where.begin.line) + ", column " +
                       std::to_string(where.begin.column) + ": " + std::string(e.description());
  return ConfigError{source_name, "", std::move(reason)};
}

}  // namespace

std::optional<toml::table> parseTomlFile(const std::string& path, std::vector<ConfigError>& errors) {
  // Read the file ourselves so "missing / unreadable" gets its own plain message.
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    errors.push_back(ConfigError{path, "", "cannot read file (missing or no permission)"});
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    errors.push_back(ConfigError{path, "", "cannot read file (I/O error)"});
    return std::nullopt;
  }
  return parseTomlText(text.str(), path, errors);
}

std::optional<toml::table> parseTomlText(std::string_view text, const std::string& source_name,
                                         std::vector<ConfigError>& errors) {
  try {
    return toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    errors.push_back(syntaxError(source_name, e));
    return std::nullopt;
  }
}

}  // namespace auv::config
