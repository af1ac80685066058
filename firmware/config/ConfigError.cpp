// ConfigError.cpp — formatting of configuration errors for start-up logs.
#include "config/ConfigError.hpp"

namespace auv::config {

std::string ConfigError::message() const {
  if (key.empty()) {
    return file + ": " + reason;
  }
  return file + ": " + key + ": " + reason;
}

std::string formatErrors(const std::vector<ConfigError>& errors) {
  std::string out;
  for (const ConfigError& e : errors) {
    out += e.message();
    out += '\n';
  }
  return out;
}

}  // namespace auv::config
