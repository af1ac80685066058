// ThrustCurve.cpp — static thrust curves (quadratic k|n|n and Blue Robotics T200) and their bounded
// inverses. Model (docs/allocation.md §5):
//   * the command is clamped to [−1, 1]; a non-finite command gives 0 N;
//   * deadband: |c| ≤ db gives 0 N; outside it the curve sees the rescaled command
//     s = (|c| − db) / (1 − db) ∈ (0, 1], so thrust is continuous at the deadband edge (no thrust gap:
//     any small thrust is producible by a command just outside the deadband);
//   * propeller thrust P(c) = +max_fwd·g(s) for c > 0, −max_rev·g(s) for c < 0, with a shape g, g(0) = 0,
//     g(1) = 1, non-decreasing on [0, 1];
//   * thrust along `direction` = direction_sign·P(c), so for direction_sign = −1 the achievable range along
//     `direction` is [−max_fwd, +max_rev] instead of [−max_rev, +max_fwd].
// Shapes: quadratic g(s) = s² (T = k|n|n with c = n/n_max); T200 g(s) = F_vB(min(s, s_pk)) / F_vB(s_pk),
// F_vB the von Benzon et al. 2022 polynomial (docs/allocation.md §6). That polynomial is NOT monotonic on
// [0, 1]: F_vB' < 0 for V > s_pk = 0.97166 (F_vB(s_pk) = 30.62 N > F_vB(1) = 30.4 N), a fit artefact near
// full command. We take its monotone envelope (thrust saturates at the peak) and normalise by the peak so
// that command ±1 gives exactly max_fwd / max_rev. Below s_pk, g = F_vB/30.62 (0.7 % below F_vB/30.4).
#include "core/allocation/ThrustCurve.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace auv::core {
namespace {

// von Benzon et al. 2022, T200 static thrust polynomial F(V) [N], V ∈ [−1, 1] normalised input
// (docs/allocation.md §6; docs/bluerov2-heavy.md §2.6). Odd: only odd-power coefficients.
constexpr Scalar kT200C9 = -140.3;
constexpr Scalar kT200C7 = 389.9;
constexpr Scalar kT200C5 = -404.1;
constexpr Scalar kT200C3 = 176.0;
constexpr Scalar kT200C1 = 8.9;
// Peak of F on [0, 1]: root of F'(V) = 0, found by 200-step bisection in double precision (tested in
// ThrustCurveTest: F' changes sign there and F is increasing below it).
constexpr Scalar kT200PeakInput = 0.9716561711867705;   //!< s_pk [-]
constexpr Scalar kT200PeakThrustN = 30.62175337062726;  //!< F(s_pk) [N]

constexpr int kInverseBisectionSteps = 60;  //!< 2⁻⁶⁰ ≈ 8.7e-19 of the bracket: below double resolution
constexpr int kInverseNewtonSteps = 8;      //!< Newton passes before the bisection fallback
constexpr Scalar kNewtonStepTol = 1e-15;    //!< relative Newton step counted as converged [-]
constexpr Scalar kDoubleEps = std::numeric_limits<Scalar>::epsilon();  //!< 2⁻⁵² [-]
/// Multiple of eps·Σ|c_k|·s^k bounding the round-off of the computed polynomial (10 Horner flops, slack 3×).
constexpr Scalar kHornerNoiseFactor = 32.0;
constexpr int kGuessIntervals = 32;  //!< Newton start: linear interpolation in a table of g⁻¹ at y = k/32

constexpr Scalar t200Polynomial(Scalar v) {
  const Scalar v2 = v * v;
  return v * (kT200C1 + v2 * (kT200C3 + v2 * (kT200C5 + v2 * (kT200C7 + v2 * kT200C9))));
}

/// dF/dV of the T200 polynomial [N].
constexpr Scalar t200Derivative(Scalar v) {
  const Scalar v2 = v * v;
  return kT200C1 + v2 * (3.0 * kT200C3 + v2 * (5.0 * kT200C5 + v2 * (7.0 * kT200C7 + v2 * 9.0 * kT200C9)));
}

/// Σ|c_k|·|v|^k: scale of the round-off in t200Polynomial(v) [N].
Scalar t200AbsPolynomial(Scalar v) {
  const Scalar a = std::abs(v);
  const Scalar v2 = v * v;
  return a * (std::abs(kT200C1) +
              v2 * (std::abs(kT200C3) +
                    v2 * (std::abs(kT200C5) + v2 * (std::abs(kT200C7) + v2 * std::abs(kT200C9)))));
}

/// −g''(s_pk)/2 of the normalised shape: g(s) ≈ 1 − κ(s_pk − s)² near the peak [-].
constexpr Scalar t200PeakCurvature() {
  const Scalar v = kT200PeakInput;
  const Scalar v2 = v * v;
  const Scalar second =
      v * (6.0 * kT200C3 + v2 * (20.0 * kT200C5 + v2 * (42.0 * kT200C7 + v2 * 72.0 * kT200C9)));
  return -0.5 * second / kT200PeakThrustN;
}
constexpr Scalar kT200PeakCurvature = t200PeakCurvature();
static_assert(kT200PeakCurvature > 0.0, "the T200 polynomial has a maximum at s_pk");

/// s_k = g⁻¹(k/32), k = 0 … 32 (s_32 = s_pk), by 60-step bisection at compile time: the Newton start.
/// Linear interpolation is within ~1e-3 of the root below the last interval (2…5 evaluations then).
constexpr std::array<Scalar, kGuessIntervals + 1> t200InverseTable() {
  std::array<Scalar, kGuessIntervals + 1> t{};
  for (int k = 0; k < kGuessIntervals; ++k) {
    const Scalar y = static_cast<Scalar>(k) / kGuessIntervals;
    Scalar lo = 0.0;
    Scalar hi = kT200PeakInput;
    for (int i = 0; i < kInverseBisectionSteps; ++i) {
      const Scalar mid = 0.5 * (lo + hi);
      if (t200Polynomial(mid) / kT200PeakThrustN < y) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    t[static_cast<std::size_t>(k)] = 0.5 * (lo + hi);
  }
  t[kGuessIntervals] = kT200PeakInput;
  return t;
}
constexpr std::array<Scalar, kGuessIntervals + 1> kT200InverseTable = t200InverseTable();

/// Normalised shape g(s), s ∈ [0, 1] → [0, 1], non-decreasing.
Scalar shape(ThrustCurveKind kind, Scalar s) {
  switch (kind) {
    case ThrustCurveKind::kT200:
      // Exactly 1 from the peak on; min() keeps round-off just below the (flat) peak from exceeding 1.
      return s >= kT200PeakInput ? 1.0 : std::min(t200Polynomial(s) / kT200PeakThrustN, 1.0);
    case ThrustCurveKind::kQuadratic:
    default:
      return s * s;
  }
}

/// s ∈ (0, s_pk) with g(s) = y for the T200 shape, y ∈ (0, 1). g is strictly increasing there.
/// Newton on F(s)/F_pk − y inside a bracket [lo, hi] that every evaluation narrows by the sign of the
/// residual; a step leaving the bracket is replaced by its midpoint. Converged when the step is below
/// kNewtonStepTol·s or the residual is within the polynomial's round-off (near the flat peak no double
/// resolves the root any better). Not converged after kInverseNewtonSteps → fixed-count bisection of the
/// remaining bracket (the former algorithm). Bounded: ≤ 8 + 60 evaluations; typically 2…5.
Scalar t200InverseShape(Scalar y) {
  Scalar lo = 0.0;
  Scalar hi = kT200PeakInput;
  Scalar s = 0.0;
  const Scalar t = y * kGuessIntervals;  // y ∈ (0, 1): t ∈ (0, 32)
  const int k = std::clamp(static_cast<int>(t), 0, kGuessIntervals - 1);
  if (k == kGuessIntervals - 1) {
    // Last interval: g⁻¹ has a square-root end at the peak; use g ≈ 1 − κ(s_pk − s)².
    s = kT200PeakInput - std::sqrt((1.0 - y) / kT200PeakCurvature);
  } else {
    const auto i = static_cast<std::size_t>(k);
    s = kT200InverseTable[i] +
        (kT200InverseTable[i + 1] - kT200InverseTable[i]) * (t - static_cast<Scalar>(k));
  }
  s = std::clamp(s, lo, hi);
  for (int i = 0; i < kInverseNewtonSteps; ++i) {
    const Scalar f = t200Polynomial(s) / kT200PeakThrustN - y;
    if (f < 0.0) {
      lo = s;
    } else if (f > 0.0) {
      hi = s;
    } else {
      return s;
    }
    const Scalar d = t200Derivative(s) / kT200PeakThrustN;
    const Scalar noise = kHornerNoiseFactor * kDoubleEps * t200AbsPolynomial(s) / kT200PeakThrustN;
    const Scalar step = f / d;  // d ≤ 0 or non-finite → next is rejected below
    const Scalar next = s - step;
    const bool in_bracket = d > 0.0 && next >= lo && next <= hi;
    if (in_bracket && (std::abs(step) <= kNewtonStepTol * s || std::abs(f) <= noise)) {
      return next;
    }
    s = in_bracket ? next : 0.5 * (lo + hi);
  }
  for (int i = 0; i < kInverseBisectionSteps; ++i) {
    const Scalar mid = 0.5 * (lo + hi);
    if (t200Polynomial(mid) / kT200PeakThrustN < y) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

/// Smallest s ∈ [0, 1] with g(s) = y, y ∈ [0, 1].
Scalar inverseShape(ThrustCurveKind kind, Scalar y) {
  if (y <= 0.0) {
    return 0.0;
  }
  switch (kind) {
    case ThrustCurveKind::kT200: {
      if (y >= 1.0) {
        return kT200PeakInput;
      }
      return t200InverseShape(y);
    }
    case ThrustCurveKind::kQuadratic:
    default:
      return std::sqrt(std::min(y, 1.0));
  }
}

}  // namespace

bool thrustCurveValid(const ThrusterParams& p) {
  const bool sign_ok = p.direction_sign == 1.0 || p.direction_sign == -1.0;
  const bool max_ok = std::isfinite(p.max_forward_thrust_n) && p.max_forward_thrust_n > 0.0 &&
                      std::isfinite(p.max_reverse_thrust_n) && p.max_reverse_thrust_n > 0.0;
  const bool db_ok =
      std::isfinite(p.deadband_command) && p.deadband_command >= 0.0 && p.deadband_command < 1.0;
  const bool rate_ok = std::isfinite(p.rate_limit_n_per_s) && p.rate_limit_n_per_s >= 0.0;
  const bool kind_ok = p.curve == ThrustCurveKind::kQuadratic || p.curve == ThrustCurveKind::kT200;
  return sign_ok && max_ok && db_ok && rate_ok && kind_ok;
}

Scalar commandToThrust(const ThrusterParams& p, Scalar command) {
  if (!std::isfinite(command)) {
    return 0.0;
  }
  const Scalar c = std::clamp(command, -1.0, 1.0);
  const Scalar db = p.deadband_command;
  const Scalar mag = std::abs(c);
  if (mag <= db || db >= 1.0) {
    return 0.0;
  }
  const Scalar s = std::min((mag - db) / (1.0 - db), 1.0);
  const Scalar g = shape(p.curve, s);
  const Scalar propeller_n = c > 0.0 ? p.max_forward_thrust_n * g : -p.max_reverse_thrust_n * g;
  return p.direction_sign < 0.0 ? -propeller_n : propeller_n;
}

Scalar thrustToCommand(const ThrusterParams& p, Scalar thrust_n) {
  if (!std::isfinite(thrust_n) || thrust_n == 0.0 || p.deadband_command >= 1.0) {
    return 0.0;
  }
  // Thrust the propeller must produce in its own positive-command sense.
  const Scalar propeller_n = p.direction_sign < 0.0 ? -thrust_n : thrust_n;
  const bool forward = propeller_n > 0.0;
  const Scalar max_n = forward ? p.max_forward_thrust_n : p.max_reverse_thrust_n;
  if (!(max_n > 0.0)) {
    return 0.0;
  }
  const Scalar y = std::min(std::abs(propeller_n) / max_n, 1.0);
  const Scalar s = inverseShape(p.curve, y);
  const Scalar db = p.deadband_command;
  // Non-zero thrust must leave the deadband even when s underflows (|c| > db strictly): any value above db
  // is ≥ nextafter(db, 1) already, so the (libm) nextafter is only needed when the sum rounds to db.
  Scalar mag = std::min(db + (1.0 - db) * s, 1.0);
  if (!(mag > db)) {
    mag = std::nextafter(db, 1.0);
  }
  return forward ? mag : -mag;
}

Scalar minThrust(const ThrusterParams& p) {
  return p.direction_sign < 0.0 ? -p.max_forward_thrust_n : -p.max_reverse_thrust_n;
}

Scalar maxThrust(const ThrusterParams& p) {
  return p.direction_sign < 0.0 ? p.max_reverse_thrust_n : p.max_forward_thrust_n;
}

}  // namespace auv::core
