// Loaded.hpp — result of loading one configuration file: a complete, validated value, or every error the
// file contains (not just the first, so a user fixes a file in one pass). Never a partial value.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "config/ConfigError.hpp"

namespace auv::config {

template <class T>
struct Loaded {
  std::optional<T> value;           //!< set only when errors is empty
  std::vector<ConfigError> errors;  //!< every problem found, in file order where possible

  [[nodiscard]] bool ok() const { return value.has_value() && errors.empty(); }

  /// The value if there are no errors, else no value and the errors ("nothing partial").
  [[nodiscard]] static Loaded fromParts(T candidate, std::vector<ConfigError>&& found) {
    Loaded out;
    if (found.empty()) {
      out.value = std::move(candidate);
    }
    out.errors = std::move(found);
    return out;
  }

  [[nodiscard]] static Loaded failure(std::vector<ConfigError>&& found) {
    Loaded out;
    out.errors = std::move(found);
    return out;
  }
};

}  // namespace auv::config
