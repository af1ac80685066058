// NumberCheck.cpp — range checks on configuration numbers and their messages.
#include "config/NumberCheck.hpp"

#include <cmath>
#include <cstdio>

namespace auv::config {

bool NumberCheck::accepts(double v) const {
  if (!std::isfinite(v)) {
    return false;
  }
  const bool above = min_inclusive ? v >= min : v > min;
  const bool below = max_inclusive ? v <= max : v < max;
  return above && below;
}

std::string NumberCheck::violation(double v) const {
  if (!std::isfinite(v)) {
    return "must be finite, got " + formatNumber(v);
  }
  if (accepts(v)) {
    return {};
  }
  return "must be " + describe() + ", got " + formatNumber(v);
}

std::string NumberCheck::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string("in ") + (min_inclusive ? "[" : "(") + formatNumber(min) + ", " + formatNumber(max) +
           (max_inclusive ? "]" : ")");
  }
  if (has_min) {
    return (min_inclusive ? ">= " : "> ") + formatNumber(min);
  }
  if (has_max) {
    return (max_inclusive ? "<= " : "< ") + formatNumber(max);
  }
  return "finite";
}

std::string formatNumber(double v) {
  if (std::isnan(v)) {
    return "nan";
  }
  if (std::isinf(v)) {
    return v > 0.0 ? "inf" : "-inf";
  }
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", v);
  return n > 0 ? std::string(buf) : std::string("?");
}

}  // namespace auv::config
