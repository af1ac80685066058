// ThrustCurve.cpp — static thrust curves (quadratic k|n|n and Blue Robotics T200) and their bounded
// inverses. Model (SPEC §2.3):
//   * the command is clamped to [−1, 1]; a non-finite command gives 0 N;
//   * deadband: |c| ≤ db gives 0 N; outside it the curve sees the rescaled command
//     s = (|c| − db) / (1 − db) ∈ (0, 1], so thrust is continuous at the deadband edge (no thrust gap:
//     any small thrust is producible by a command just outside the deadband);
//   * propeller thrust P(c) = +max_fwd·g(s) for c > 0, −max_rev·g(s) for c < 0, with a shape g, g(0) = 0,
//     g(1) = 1, non-decreasing on [0, 1];
//   * thrust along `direction` = direction_sign·P(c), so for direction_sign = −1 the achievable range along
//     `direction` is [−max_fwd, +max_rev] instead of [−max_rev, +max_fwd].
// Shapes: quadratic g(s) = s² (T = k|n|n with c = n/n_max); T200 g(s) = F_vB(min(s, s_pk)) / F_vB(s_pk),
// F_vB the von Benzon et al. 2022 polynomial (reference/allocation.md). That polynomial is NOT monotonic on
// [0, 1]: F_vB' < 0 for V > s_pk = 0.97166 (F_vB(s_pk) = 30.62 N > F_vB(1) = 30.4 N), a fit artefact near
// full command. We take its monotone envelope (thrust saturates at the peak) and normalise by the peak so
// that command ±1 gives exactly max_fwd / max_rev. Below s_pk, g = F_vB/30.62 (0.7 % below F_vB/30.4).
#include "core/allocation/ThrustCurve.hpp"

#include <algorithm>
#include <cmath>

namespace auv::core {
namespace {

// von Benzon et al. 2022, T200 static thrust polynomial F(V) [N], V ∈ [−1, 1] normalised input
// (reference/allocation.md; npsauv.md §9.2). Odd: only odd-power coefficients.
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

Scalar t200Polynomial(Scalar v) {
  const Scalar v2 = v * v;
  return v * (kT200C1 + v2 * (kT200C3 + v2 * (kT200C5 + v2 * (kT200C7 + v2 * kT200C9))));
}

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
      // g is strictly increasing on [0, s_pk]: fixed-count bisection, deterministic cost.
      Scalar lo = 0.0;
      Scalar hi = kT200PeakInput;
      for (int i = 0; i < kInverseBisectionSteps; ++i) {
        const Scalar mid = 0.5 * (lo + hi);
        if (shape(kind, mid) < y) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      return 0.5 * (lo + hi);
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
  const bool db_ok = std::isfinite(p.deadband_command) && p.deadband_command >= 0.0 &&
                     p.deadband_command < 1.0;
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
  // Non-zero thrust must leave the deadband even when s underflows (|c| > db strictly).
  const Scalar just_outside = std::nextafter(db, 1.0);
  const Scalar mag = std::clamp(db + (1.0 - db) * s, just_outside, 1.0);
  return forward ? mag : -mag;
}

Scalar minThrust(const ThrusterParams& p) {
  return p.direction_sign < 0.0 ? -p.max_forward_thrust_n : -p.max_reverse_thrust_n;
}

Scalar maxThrust(const ThrusterParams& p) {
  return p.direction_sign < 0.0 ? p.max_reverse_thrust_n : p.max_forward_thrust_n;
}

}  // namespace auv::core
