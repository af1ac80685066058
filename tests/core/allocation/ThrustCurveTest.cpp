// ThrustCurveTest.cpp — command ↔ thrust for the quadratic and T200 curves: deadband, asymmetry,
// direction_sign, monotonicity of the T200 shape, and round trips of the bounded inverse.
#include "core/allocation/ThrustCurve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>

namespace auv::core {
namespace {

// von Benzon et al. 2022 polynomial, recomputed here independently of the implementation [N].
double vonBenzon(double v) {
  return -140.3 * std::pow(v, 9) + 389.9 * std::pow(v, 7) - 404.1 * std::pow(v, 5) + 176.0 * std::pow(v, 3) +
         8.9 * v;
}

ThrusterParams makeParams(ThrustCurveKind kind, double fwd, double rev, double db, double sign) {
  ThrusterParams p;
  p.curve = kind;
  p.max_forward_thrust_n = fwd;
  p.max_reverse_thrust_n = rev;
  p.deadband_command = db;
  p.direction_sign = sign;
  return p;
}

struct CurveCase {
  ThrustCurveKind kind;
  double fwd_n;
  double rev_n;
  double deadband;
  double sign;
};

void PrintTo(const CurveCase& c, std::ostream* os) {
  *os << (c.kind == ThrustCurveKind::kT200 ? "T200" : "quadratic") << " +" << c.fwd_n << "/-" << c.rev_n
      << " N, db " << c.deadband << ", sign " << c.sign;
}

class CurveRoundTrip : public ::testing::TestWithParam<CurveCase> {};

TEST_P(CurveRoundTrip, DeadbandAsymmetryAndSign) {
  const CurveCase c = GetParam();
  const ThrusterParams p = makeParams(c.kind, c.fwd_n, c.rev_n, c.deadband, c.sign);
  // Full command: ±max, swapped by direction_sign.
  EXPECT_DOUBLE_EQ(commandToThrust(p, 1.0), c.sign * c.fwd_n);
  EXPECT_DOUBLE_EQ(commandToThrust(p, -1.0), -c.sign * c.rev_n);
  EXPECT_DOUBLE_EQ(maxThrust(p), c.sign > 0 ? c.fwd_n : c.rev_n);
  EXPECT_DOUBLE_EQ(minThrust(p), c.sign > 0 ? -c.rev_n : -c.fwd_n);
  EXPECT_NE(maxThrust(p), -minThrust(p));  // asymmetric
  // Deadband: |c| ≤ db → 0 N, and 0 N → command 0.
  EXPECT_EQ(commandToThrust(p, c.deadband), 0.0);
  EXPECT_EQ(commandToThrust(p, -c.deadband), 0.0);
  EXPECT_EQ(commandToThrust(p, 0.5 * c.deadband), 0.0);
  EXPECT_EQ(thrustToCommand(p, 0.0), 0.0);
  // Clamping of out-of-range inputs.
  EXPECT_DOUBLE_EQ(commandToThrust(p, 3.0), commandToThrust(p, 1.0));
  EXPECT_DOUBLE_EQ(thrustToCommand(p, 1e6), thrustToCommand(p, maxThrust(p)));
  EXPECT_EQ(thrustToCommand(p, std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(commandToThrust(p, std::numeric_limits<double>::quiet_NaN()), 0.0);

  // The T200 shape saturates at its peak s_pk: commands beyond it give max thrust, so the
  // command → thrust → command round trip is tested up to there.
  const double s_max = c.kind == ThrustCurveKind::kT200 ? 0.97 : 1.0;
  double worst_cmd = 0.0;
  double worst_thrust = 0.0;
  for (int k = -1000; k <= 1000; ++k) {
    const double s = s_max * std::abs(k) / 1000.0;
    const double cmd = (k < 0 ? -1.0 : 1.0) * (c.deadband + (1.0 - c.deadband) * s);
    if (k == 0) {
      continue;
    }
    const double t = commandToThrust(p, cmd);
    // Sign: positive command pushes along direction·sign.
    EXPECT_GT(t * cmd * c.sign, 0.0) << cmd;
    const double back = thrustToCommand(p, t);
    worst_cmd = std::max(worst_cmd, std::abs(back - cmd));
    // thrust → command → thrust over the whole achievable range, including tiny thrusts.
    const double t_req = (k < 0 ? minThrust(p) : maxThrust(p)) * std::pow(std::abs(k) / 1000.0, 3);
    const double cmd2 = thrustToCommand(p, t_req);
    EXPECT_GT(std::abs(cmd2), c.deadband) << t_req;  // non-zero thrust leaves the deadband
    EXPECT_LE(std::abs(cmd2), 1.0);
    worst_thrust = std::max(worst_thrust, std::abs(commandToThrust(p, cmd2) - t_req));
  }
  EXPECT_LT(worst_cmd, 1e-9);
  EXPECT_LT(worst_thrust, 1e-12 * c.fwd_n);
  // Tiny thrust still maps outside the deadband.
  EXPECT_GT(std::abs(thrustToCommand(p, 1e-300)), c.deadband);
  EXPECT_GT(std::abs(thrustToCommand(p, -1e-300)), c.deadband);
}

INSTANTIATE_TEST_SUITE_P(Curves, CurveRoundTrip,
                         ::testing::Values(CurveCase{ThrustCurveKind::kQuadratic, 40.0, 25.0, 0.0, 1.0},
                                           CurveCase{ThrustCurveKind::kQuadratic, 40.0, 25.0, 0.05, -1.0},
                                           CurveCase{ThrustCurveKind::kT200, 51.5, 39.9, 0.07,
                                                     1.0},  // uf-mil/mil2 #570
                                           CurveCase{ThrustCurveKind::kT200, 51.5, 39.9, 0.07, -1.0},
                                           CurveCase{ThrustCurveKind::kT200, 30.4, 30.4 / 1.3, 0.0, 1.0}));

TEST(ThrustCurve, QuadraticIsKnn) {
  const ThrusterParams p = makeParams(ThrustCurveKind::kQuadratic, 40.0, 25.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(commandToThrust(p, 0.5), 40.0 * 0.25);
  EXPECT_DOUBLE_EQ(commandToThrust(p, -0.5), -25.0 * 0.25);
  const ThrusterParams q = makeParams(ThrustCurveKind::kQuadratic, 40.0, 25.0, 0.2, 1.0);
  EXPECT_DOUBLE_EQ(commandToThrust(q, 0.6), 40.0 * 0.25);  // s = (0.6 − 0.2)/0.8 = 0.5
}

TEST(ThrustCurve, T200PolynomialPeakAndShape) {
  // The published polynomial is not monotonic on [0, 1]: it peaks at s_pk ≈ 0.97166 above F(1) = 30.4 N.
  EXPECT_NEAR(vonBenzon(1.0), 30.4, 1e-9);
  EXPECT_GT(vonBenzon(0.97166), vonBenzon(1.0));
  const double s_pk = 0.9716561711867705;
  EXPECT_LT(vonBenzon(s_pk - 1e-4), vonBenzon(s_pk));
  EXPECT_LT(vonBenzon(s_pk + 1e-4), vonBenzon(s_pk));
  // Our shape: g = F(min(s, s_pk)) / F(s_pk), non-decreasing on [0, 1], strictly below s_pk.
  const ThrusterParams p = makeParams(ThrustCurveKind::kT200, 1.0, 1.0, 0.0, 1.0);
  double prev = 0.0;
  for (int k = 1; k <= 100000; ++k) {
    const double s = k / 100000.0;
    const double g = commandToThrust(p, s);
    if (s < s_pk) {
      EXPECT_GT(g, prev) << s;
      EXPECT_NEAR(g, vonBenzon(s) / vonBenzon(s_pk), 1e-12) << s;
    } else {
      EXPECT_GE(g, prev) << s;
      EXPECT_DOUBLE_EQ(g, 1.0);
    }
    prev = g;
  }
  // Full-scale thrust is commanded at the peak, never beyond (smallest command).
  EXPECT_NEAR(thrustToCommand(p, 1.0), s_pk, 1e-12);
}

// Smallest command c ∈ [0, 1] with commandToThrust(p, c) ≥ t (p: no deadband, sign +1): 200-step bisection on
// the public forward curve, independent of the inverse under test.
double referenceCommand(const ThrusterParams& p, double t) {
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (commandToThrust(p, mid) < t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

TEST(ThrustCurve, T200InverseMatchesReferenceBisection) {
  const ThrusterParams p = makeParams(ThrustCurveKind::kT200, 1.0, 1.0, 0.0, 1.0);  // thrust = shape g
  double worst_rel = 0.0;
  double worst_flat = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    // Linear sweep of (0, 1) plus a log sweep down to 1e-30 and up towards the flat peak (1 − y to 1e-16).
    const double ys[3] = {k / 20000.0, std::pow(10.0, -30.0 * k / 20000.0),
                          1.0 - std::pow(10.0, -16.0 * k / 20000.0)};
    for (const double y : ys) {
      const double c = thrustToCommand(p, y);
      if (y <= 1.0 - 1e-6) {
        // Well-conditioned (g' not small): the root is determined to double precision.
        const double ref = referenceCommand(p, y);
        worst_rel = std::max(worst_rel, std::abs(c - ref) / ref);
      } else {
        // Flat top (g' → 0 at s_pk): many commands give y within the polynomial's round-off; the thrust
        // they produce is what matters.
        worst_flat = std::max(worst_flat, std::abs(commandToThrust(p, c) - y));
      }
    }
  }
  EXPECT_LT(worst_rel, 1e-12);
  EXPECT_LT(worst_flat, 1e-13);
}

TEST(ThrustCurve, ValidityCheck) {
  EXPECT_TRUE(thrustCurveValid(makeParams(ThrustCurveKind::kT200, 51.5, 39.9, 0.07, 1.0)));
  EXPECT_FALSE(thrustCurveValid(makeParams(ThrustCurveKind::kT200, 0.0, 39.9, 0.07, 1.0)));
  EXPECT_FALSE(thrustCurveValid(makeParams(ThrustCurveKind::kT200, 51.5, 39.9, 1.0, 1.0)));
  EXPECT_FALSE(thrustCurveValid(makeParams(ThrustCurveKind::kT200, 51.5, 39.9, 0.07, 0.5)));
}

}  // namespace
}  // namespace auv::core
