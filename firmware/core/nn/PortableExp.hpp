// PortableExp.hpp — exp(x) and the logistic σ(z) of the NN controller from additions, multiplications and
// bit operations only, so that (1) every IEEE-754 double target gives the same bits (no libm: glibc's exp
// differs in the last bit between its FMA and non-FMA variants, newlib's may differ from both), and (2) the
// compiler can vectorise the loop over the 60 hidden units (a libm call cannot be). docs/nn-controller.md
// §13.
//
// Method (Cody & Waite range reduction, Taylor polynomial):
//   x clamped to [−708, 709], so that 2ⁿ below is a normal number (n ∈ [−1021, 1023]);
//   n = round(x / ln 2) by the 1.5·2⁵² shift (round to nearest, the default mode), r = x − n·ln 2 with ln 2
//   split in two (ln2_hi has 32 trailing zero bits, so n·ln2_hi is exact): |r| ≤ ln 2 / 2 + 2⁻⁴⁰;
//   exp(r) = Σ_{k=0}^{13} r^k / k!  (Horner): the truncation error is below r¹⁴/14! ≤ 4.2e-18, i.e. under
//   0.04 ulp relative to exp(r) ≥ 0.7;
//   exp(x) = exp(r) · 2ⁿ, 2ⁿ built in the exponent field (exact).
// Accuracy: at most 1.15 ulp from exp(x) measured over 4·10⁶ random points of the range (90 % correctly
// rounded; glibc's exp is below 1 ulp); tests/core/nn/PortableExpTest.cpp checks ≤ 2 ulp against long-double
// exp. Outside [−708, 709] the result is that of the bound:
// exp(−708) ≈ 3.3e-308 instead of a smaller or subnormal value, exp(709) ≈ 8.2e307 instead of a larger one
// or +inf. For σ(z) this means σ(z) = 1/(1 + 8.2e307) ≈ 1.2e-308 for z < −709 where libm gives 0 — a
// difference no control output can show. A NaN stays NaN.
// Constants: ln2_hi, ln2_lo as in fdlibm's e_exp.c (Sun Microsystems, 1993); 1/k! rounded by the compiler.
#pragma once

#include <bit>
#include <cstdint>

#include "core/Types.hpp"

namespace auv::core {

inline constexpr Scalar kExpArgMin = -708.0;  //!< smallest argument used [-]: 2ⁿ ≥ 2⁻¹⁰²¹ stays normal
inline constexpr Scalar kExpArgMax = 709.0;  //!< largest argument used [-]: 2ⁿ ≤ 2¹⁰²³

/// x limited to [kExpArgMin, kExpArgMax] (a NaN stays NaN). Kept out of the loops that should vectorise: GCC
/// does not if-convert a floating-point comparison under its default -ftrapping-math.
[[nodiscard]] inline Scalar expArgClamp(Scalar x) {
  if (x < kExpArgMin) {
    return kExpArgMin;
  }
  return x > kExpArgMax ? kExpArgMax : x;
}

/// exp(x) for x in [kExpArgMin, kExpArgMax] (outside it the result is meaningless: use portableExp). No
/// branch, so a loop over it vectorises.
[[nodiscard]] inline Scalar expInRange(Scalar x) {
  constexpr Scalar kInvLn2 = 0x1.71547652b82fep0;   // 1 / ln 2
  constexpr Scalar kLn2Hi = 0x1.62e42fee00000p-1;   // fdlibm ln2_hi
  constexpr Scalar kLn2Lo = 0x1.a39ef35793c76p-33;  // fdlibm ln2_lo = ln 2 − ln2_hi
  constexpr Scalar kRoundShift = 0x1.8p52;  // v + 1.5·2⁵² − 1.5·2⁵² = round(v) for |v| < 2⁵¹
  constexpr std::uint64_t kShiftBits = std::bit_cast<std::uint64_t>(kRoundShift);
  constexpr std::uint64_t kExponentBias = 1023U;
  constexpr int kMantissaBits = 52;
  const Scalar shifted = x * kInvLn2 + kRoundShift;  // n sits in the low mantissa bits
  const Scalar n = shifted - kRoundShift;
  const Scalar r = (x - n * kLn2Hi) - n * kLn2Lo;
  // Σ r^k / k!, k = 0 … 13, by Horner from the highest term.
  Scalar p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;  // 1/12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2ⁿ: (n + 1023) in the exponent field; n is the low bits of `shifted` (two's complement through the
  // unsigned wrap-around), n + 1023 ∈ [2, 2046].
  const std::uint64_t n_bits = std::bit_cast<std::uint64_t>(shifted) - kShiftBits;
  const Scalar two_n = std::bit_cast<Scalar>((n_bits + kExponentBias) << kMantissaBits);
  return p * two_n;
}

/// exp(x), the same bits on every IEEE-754 target (see the file comment for the method and the bound).
[[nodiscard]] inline Scalar portableExp(Scalar x) {
  return expInRange(expArgClamp(x));
}

/// σ(zᵢ) = 1 / (1 + e^(−zᵢ)) ∈ (0, 1] for i < N, from portableExp: finite for every finite z. Two passes
/// (the clamp, then the branch-free rest) so that the second vectorises.
template <int N>
void portableLogistic(const Scalar* z, Scalar* sigma) {
  for (int i = 0; i < N; ++i) {
    sigma[i] = expArgClamp(-z[i]);
  }
  for (int i = 0; i < N; ++i) {
    sigma[i] = 1.0 / (1.0 + expInRange(sigma[i]));
  }
}

}  // namespace auv::core
