// NumberCheck.hpp — the admissible range of one configuration number (> 0, ≥ 0, in [a, b), …) and the
// words used to explain a violation. Every number read from a config file is also required to be finite:
// TOML allows `nan` and `inf`, and neither is a meaningful gain, limit or position.
#pragma once

#include <limits>
#include <string>

namespace auv::config {

struct NumberCheck {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  [[nodiscard]] static constexpr NumberCheck anyFinite() { return NumberCheck{}; }
  [[nodiscard]] static constexpr NumberCheck positive() {  // (0, ∞)
    return NumberCheck{0.0, std::numeric_limits<double>::infinity(), false, true};
  }
  [[nodiscard]] static constexpr NumberCheck nonNegative() {  // [0, ∞)
    return NumberCheck{0.0, std::numeric_limits<double>::infinity(), true, true};
  }
  [[nodiscard]] static constexpr NumberCheck closed(double lo, double hi) {
    return NumberCheck{lo, hi, true, true};
  }
  [[nodiscard]] static constexpr NumberCheck halfOpen(double lo, double hi) {  // [lo, hi)
    return NumberCheck{lo, hi, true, false};
  }
  [[nodiscard]] static constexpr NumberCheck open(double lo, double hi) {
    return NumberCheck{lo, hi, false, false};
  }
  [[nodiscard]] static constexpr NumberCheck leftOpen(double lo, double hi) {  // (lo, hi]
    return NumberCheck{lo, hi, false, true};
  }

  /// True when v is finite and inside the range.
  [[nodiscard]] bool accepts(double v) const;

  /// Empty when v is accepted, else the reason, e.g. "must be > 0, got -3" or "must be finite, got nan".
  [[nodiscard]] std::string violation(double v) const;

  /// The range in words: "finite", "> 0", ">= 0", "in [0, 1)".
  [[nodiscard]] std::string describe() const;
};

/// Shortest faithful text of a number for messages: "%.9g", and "nan" / "inf" / "-inf".
[[nodiscard]] std::string formatNumber(double v);

}  // namespace auv::config
