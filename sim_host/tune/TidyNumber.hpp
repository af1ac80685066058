// TidyNumber.hpp — rounding to significant digits and the one text form of a number in auv_tune's output,
// so the generated controller file is deterministic and tidy (docs/gain-design.md §4): 3 significant digits
// for gains, 2 for Λ, decimal notation (no exponent) with at least one digit after the point, which TOML
// reads as a float.
#pragma once

#include <string>

namespace auv::tune {

/// value rounded to `digits` significant digits (half away from zero), as the double nearest to that decimal
/// (what a TOML reader parses from tidyText); 0 stays 0. digits ≥ 1.
[[nodiscard]] double roundSignificant(double value, int digits);

/// The shortest decimal text of a value already rounded to ≤ `digits` significant digits, e.g.
/// 0.0005 → "0.0005", 96.6 → "96.6", 1000 → "1000.0", 220 → "220.0". Values with |v| < 1e-9 print "0.0".
[[nodiscard]] std::string tidyText(double value, int digits);

}  // namespace auv::tune
