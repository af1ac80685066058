// TidyNumber.cpp — significant-digit rounding and its text (TidyNumber.hpp).
#include "sim_host/tune/TidyNumber.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

namespace auv::tune {

namespace {

constexpr double kZeroBelow = 1e-9;  // smaller magnitudes print as 0 (no gain of this tool is that small)

/// Decimal exponent of |value| (floor(log10|value|)) for value ≠ 0.
int decade(double value) {
  return static_cast<int>(std::floor(std::log10(std::fabs(value))));
}

}  // namespace

double roundSignificant(double value, int digits) {
  if (std::fabs(value) < kZeroBelow || !std::isfinite(value)) {
    return std::isfinite(value) ? 0.0 : value;
  }
  const double unit = std::pow(10.0, decade(value) - (digits - 1));
  double rounded = std::round(value / unit) * unit;
  // Rounding up can carry into the next decade (9.996 → 10.0); the unit stays right either way.
  if (std::fabs(rounded) < kZeroBelow) {
    return 0.0;
  }
  // rounded·unit is within an ulp of the decimal; the double a reader parses from the decimal text is the
  // nearest one to it. Return that one, so a value read back from the file is bit-identical (0.69, not
  // 0.69 + 1 ulp).
  std::array<char, 64> buffer{};
  (void)std::snprintf(buffer.data(), buffer.size(), "%.*e", digits - 1, rounded);
  return std::strtod(buffer.data(), nullptr);
}

std::string tidyText(double value, int digits) {
  if (std::fabs(value) < kZeroBelow) {
    return "0.0";
  }
  const int decimals = std::max(0, (digits - 1) - decade(value));
  std::array<char, 64> buffer{};
  const int written = std::snprintf(buffer.data(), buffer.size(), "%.*f", decimals, value);
  std::string text(buffer.data(), written > 0 ? static_cast<std::size_t>(written) : 0U);
  if (text.find('.') == std::string::npos) {
    return text + ".0";
  }
  while (text.back() == '0') {
    text.pop_back();
  }
  if (text.back() == '.') {
    text.push_back('0');
  }
  return text;
}

}  // namespace auv::tune
