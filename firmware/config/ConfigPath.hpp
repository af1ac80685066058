// ConfigPath.hpp — how one config file names another: a relative path is relative to the folder of the file
// that names it (so a config tree can be copied anywhere), an absolute path stays as it is.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "config/ConfigError.hpp"
#include "config/Loaded.hpp"

namespace auv::config {

/// `relative` resolved against the folder of `naming_file`, lexically normalised; absolute paths unchanged.
[[nodiscard]] std::string resolveBeside(const std::string& naming_file, const std::string& relative);

/// The error against the naming file when a file it names is missing or rejected: "cannot read <file>" or
/// "rejected (see its errors): <file>", under `dotted_key` of `naming_file`.
[[nodiscard]] ConfigError namedFileError(const std::string& naming_file, const std::string& dotted_key,
                                         const std::string& resolved);

/// Takes a named file's load result: its own errors (which name that file) are appended to `errors`; on
/// success the value moves to `out`, otherwise namedFileError() is appended too. Returns loaded.ok().
template <class T>
bool takeNamedFile(Loaded<T>&& loaded, T& out, std::vector<ConfigError>& errors,
                   const std::string& naming_file, const std::string& dotted_key,
                   const std::string& resolved) {
  for (ConfigError& e : loaded.errors) {
    errors.push_back(std::move(e));
  }
  if (loaded.ok()) {
    out = std::move(*loaded.value);
    return true;
  }
  errors.push_back(namedFileError(naming_file, dotted_key, resolved));
  return false;
}

}  // namespace auv::config
