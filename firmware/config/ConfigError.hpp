// ConfigError.hpp — one problem found in a configuration file: which file, which key, what is wrong.
// The firmware refuses to start on any of them (docs/architecture.md §6), so every message must let a user
// fix the file without reading the loader's source.
#pragma once

#include <string>
#include <vector>

namespace auv::config {

struct ConfigError {
  std::string file;    //!< path as given to the loader
  std::string key;     //!< full dotted key, e.g. "thruster[3].direction"; empty for whole-file problems
  std::string reason;  //!< what is wrong and what was expected, e.g. "must be > 0, got -3 (line 12)"

  /// "<file>: <key>: <reason>" ("<file>: <reason>" when key is empty).
  [[nodiscard]] std::string message() const;
};

/// All messages, one per line (for start-up logs). Empty string for no errors.
[[nodiscard]] std::string formatErrors(const std::vector<ConfigError>& errors);

}  // namespace auv::config
