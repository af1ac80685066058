// ConfigPath.cpp — see ConfigPath.hpp.
#include "config/ConfigPath.hpp"

#include <filesystem>

namespace auv::config {

std::string resolveBeside(const std::string& naming_file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) {
    return relative;
  }
  return (std::filesystem::path(naming_file).parent_path() / p).lexically_normal().string();
}

ConfigError namedFileError(const std::string& naming_file, const std::string& dotted_key,
                           const std::string& resolved) {
  const bool unreadable = !std::filesystem::is_regular_file(resolved);
  return {naming_file, dotted_key, (unreadable ? "cannot read " : "rejected (see its errors): ") + resolved};
}

}  // namespace auv::config
