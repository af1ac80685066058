// TomlFile.cpp — TOML parsing with errors reported as ConfigError (file, no key, reason with line).
#include "config/TomlFile.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "config/ConfigPath.hpp"

namespace auv::config {
namespace {

ConfigError syntaxError(const std::string& source_name, const toml::parse_error& e) {
  const toml::source_region& where = e.source();
  std::string reason = "TOML syntax error at line " + std::to_string(where.begin.line) + ", column " +
                       std::to_string(where.begin.column) + ": " + std::string(e.description());
  return ConfigError{source_name, "", std::move(reason)};
}

std::string lineOf(const toml::node& node) {
  const std::size_t line = node.source().begin.line;
  return line == 0 ? std::string() : " (line " + std::to_string(line) + ")";
}

/// `top` laid over `base`: tables merge key by key, anything else replaces. Nodes are moved, so they keep
/// their source (file and line).
void overlay(toml::table& base, toml::table&& top) {
  for (auto&& [key, node] : top) {
    toml::node* under = base.get(key.str());
    if (under != nullptr && under->is_table() && node.is_table()) {
      overlay(*under->as_table(), std::move(*node.as_table()));
    } else {
      base.insert_or_assign(key, std::move(node));
    }
  }
}

std::string identity(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  return ec ? std::filesystem::path(path).lexically_normal().string() : p.string();
}

std::optional<toml::table> parseWithIncludes(const std::string& path, std::vector<std::string>& chain,
                                             std::vector<ConfigError>& errors) {
  std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return std::nullopt;
  }
  const toml::node* inc = doc->get("include");
  if (inc == nullptr) {
    return doc;
  }
  const auto* name = inc->as_string();
  if (name == nullptr || name->get().empty()) {
    errors.push_back({path, "include",
                      "expected the path of the included file (a non-empty string, relative to this file)" +
                          lineOf(*inc)});
    return std::nullopt;
  }
  const std::string included = resolveBeside(path, name->get());
  const std::string id = identity(included);
  if (std::find(chain.begin(), chain.end(), id) != chain.end()) {
    std::string cycle;
    for (const std::string& c : chain) {
      cycle += std::filesystem::path(c).filename().string() + " -> ";
    }
    errors.push_back(
        {path, "include",
         "include cycle: " + cycle + std::filesystem::path(id).filename().string() + lineOf(*inc)});
    return std::nullopt;
  }
  if (static_cast<int>(chain.size()) >= kMaxIncludeDepth) {
    errors.push_back(
        {path, "include",
         "includes nest deeper than " + std::to_string(kMaxIncludeDepth) + " files" + lineOf(*inc)});
    return std::nullopt;
  }
  chain.push_back(id);
  std::optional<toml::table> base = parseWithIncludes(included, chain, errors);
  chain.pop_back();
  if (!base) {
    errors.push_back(namedFileError(path, "include", included));
    return std::nullopt;
  }
  doc->erase("include");
  overlay(*base, std::move(*doc));
  return base;
}

}  // namespace

std::optional<toml::table> parseTomlFileWithIncludes(const std::string& path,
                                                     std::vector<ConfigError>& errors) {
  std::vector<std::string> chain{identity(path)};
  return parseWithIncludes(path, chain, errors);
}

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
