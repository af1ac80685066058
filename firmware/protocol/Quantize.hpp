// Quantize.hpp — physical value ↔ fixed-point raw value, the one place where rounding happens.
// raw = llround(clamp(value · scale)) (half away from zero, independent of the FP rounding mode),
// physical = raw · factor. Pure and deterministic, so the offline runner and a HIL run over vcan see
// bit-identical numbers. Worst quantisation error of an unclamped value: factor / 2.
#pragma once

#include <cmath>
#include <cstdint>

namespace auv::protocol {

/// Fixed-point description of one signal: physical = raw · factor; raw ∈ [raw_min, raw_max].
struct FixedPoint {
  double factor;  //!< physical units per LSB, as written in the DBC
  double scale;   //!< 1 / factor (exact where the DBC factor is a power of ten's inverse)
  std::int64_t raw_min;
  std::int64_t raw_max;
};

/// std::llround(x) for finite |x| < 2^52 (half away from zero), inline instead of the libm call: the
/// truncation t is exact, and so is x − t (x and t lie within a factor of two of each other, or t = 0).
/// Every scaled value quantize() rounds lies far inside that range. Without branches: the fraction of a
/// measured value is noise, and a branch on it is mispredicted half the time. O(1).
[[nodiscard]] inline std::int64_t roundHalfAway(double x) {
  const auto t = static_cast<std::int64_t>(x);
  const double frac = x - static_cast<double>(t);
  return t + static_cast<std::int64_t>(frac >= 0.5) - static_cast<std::int64_t>(frac <= -0.5);
}

/// Quantise one finite value; clamps to [raw_min, raw_max] and sets `saturated` when it had to (the value
/// lies half an LSB or more beyond a range end).
/// Precondition: std::isfinite(value) (the encoders check first). O(1).
[[nodiscard]] inline std::int64_t quantize(double value, const FixedPoint& fp, bool& saturated) {
  const double scaled = value * fp.scale;
  // Saturation is decided on the value llround() would give, not on `scaled` itself: a value within half an
  // LSB of a range end rounds onto it and is representable. The range end itself can scale to just past it
  // (EscFeedback's 3276.7 N · 10 = 32767.000000000004 in doubles), and reporting that as clamped made a
  // decoded message re-encode as kSaturated (found by tests/fuzz fuzz_frames, docs/fuzzing.md §6).
  // hi + 0.5 and lo − 0.5 are exact: every raw range here is far below 2^52.
  const auto lo = static_cast<double>(fp.raw_min);
  const auto hi = static_cast<double>(fp.raw_max);
  if (scaled >= hi + 0.5) {
    saturated = true;
    return fp.raw_max;
  }
  if (scaled <= lo - 0.5) {
    saturated = true;
    return fp.raw_min;
  }
  return roundHalfAway(scaled);
}

/// Physical value of a raw value. O(1).
[[nodiscard]] inline double dequantize(std::int64_t raw, const FixedPoint& fp) {
  return static_cast<double>(raw) * fp.factor;
}

/// Raw value inside the signal's DBC range. O(1).
[[nodiscard]] constexpr bool rawInRange(std::int64_t raw, const FixedPoint& fp) {
  return raw >= fp.raw_min && raw <= fp.raw_max;
}

}  // namespace auv::protocol
