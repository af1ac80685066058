// NnControllerTest.cpp — acceptance tests of the two-layer NN controller (docs/nn-controller.md §5): the
// weight updates against an independent plain-loop transcription of the tuning laws (with σ̂′ formed as the
// full 61×60 matrix), the F = G = 0 reduction, bias rows, angle wrapping, non-finite guards, PD mode,
// determinism, projection and the body-frame transform.
#include "core/nn/NnController.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>

#include "core/Kinematics.hpp"

namespace auv::core {
namespace {

constexpr Scalar kPi = std::numbers::pi_v<Scalar>;
constexpr Scalar kNan = std::numeric_limits<Scalar>::quiet_NaN();
constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

// ---------------------------------------------------------------------------------------------------
// Independent reference: the tuning laws exactly as written, over std::array<double>, nested loops.
// Only J(η) comes from production (core/Kinematics, tested in KinematicsTest).
// ---------------------------------------------------------------------------------------------------
constexpr int kIn = 31;      // x̄
constexpr int kHid = 60;     // σ
constexpr int kHidBar = 61;  // σ̄
constexpr int kOut = 6;

using WArr = std::array<std::array<double, kOut>, kHidBar>;  // W[i][k]
using VArr = std::array<std::array<double, kHid>, kIn>;      // V[i][h]
using Vec6 = std::array<double, kOut>;

struct RefNet {
  WArr w{};
  VArr v{};
};

struct RefOut {
  Vec6 e{};
  Vec6 r{};
  Vec6 f_hat{};
  Vec6 tau_earth{};
  Vec6 tau_body{};
  double w_norm = 0.0;  // after the update
  double v_norm = 0.0;
};

RefNet toRef(const NnWMatrix& w, const NnVMatrix& v) {
  RefNet n;
  for (int i = 0; i < kHidBar; ++i) {
    for (int k = 0; k < kOut; ++k) {
      n.w[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = w(i, k);
    }
  }
  for (int i = 0; i < kIn; ++i) {
    for (int h = 0; h < kHid; ++h) {
      n.v[static_cast<std::size_t>(i)][static_cast<std::size_t>(h)] = v(i, h);
    }
  }
  return n;
}

double wrapRef(double a) {
  while (a > kPi) {
    a -= 2.0 * kPi;
  }
  while (a <= -kPi) {
    a += 2.0 * kPi;
  }
  return a;
}

// Deliberately wrong variants of the laws, used only to show that the comparison can see them.
struct RefVariant {
  double sigma_prime_sign = 1.0;  // −1: "+F σ̂′ z rᵀ" instead of "−F σ̂′ z rᵀ"
  bool v_law_uses_new_w = false;  // true: V̂ law evaluated with the already-updated Ŵ
};

// One NN-mode step of the reference; updates net in place, returns the outputs.
RefOut refStep(const NnControllerParams& p, const ReferenceSample& ref, const Measurement& meas, RefNet& net,
               const RefVariant& variant = RefVariant{}) {
  using std::size_t;
  const Matrix6 jm = jacobian(meas.eta);
  double jac[kOut][kOut];
  for (int i = 0; i < kOut; ++i) {
    for (int k = 0; k < kOut; ++k) {
      jac[i][k] = jm(i, k);
    }
  }
  RefOut o;
  double eta_dot[kOut];
  for (int i = 0; i < kOut; ++i) {
    eta_dot[i] = 0.0;
    for (int k = 0; k < kOut; ++k) {
      eta_dot[i] += jac[i][k] * meas.nu[k];
    }
  }
  for (int i = 0; i < kOut; ++i) {
    double e = ref.eta_d[i] - meas.eta[i];
    if (i == 3 || i == 5) {
      e = wrapRef(e);
    }
    o.e[static_cast<size_t>(i)] = e;
    const double e_dot = ref.eta_d_dot[i] - eta_dot[i];
    o.r[static_cast<size_t>(i)] = e_dot + p.lambda[i] * e;
  }
  // x̄ = [1; scale ⊙ (η̇d, η̈d, ηd, η̇, η)]
  double xb[kIn];
  xb[0] = 1.0;
  for (int i = 0; i < kOut; ++i) {
    xb[1 + 0 + i] = ref.eta_d_dot[i];
    xb[1 + 6 + i] = ref.eta_d_ddot[i];
    xb[1 + 12 + i] = ref.eta_d[i];
    xb[1 + 18 + i] = eta_dot[i];
    xb[1 + 24 + i] = meas.eta[i];
  }
  for (int i = 0; i < kIn - 1; ++i) {
    xb[1 + i] *= p.input_scale[i];
  }
  double zz[kHid];
  double sig[kHid];
  for (int h = 0; h < kHid; ++h) {
    zz[h] = 0.0;
    for (int i = 0; i < kIn; ++i) {
      zz[h] += net.v[static_cast<size_t>(i)][static_cast<size_t>(h)] * xb[i];
    }
    sig[h] = 1.0 / (1.0 + std::exp(-zz[h]));
  }
  double sb[kHidBar];
  sb[0] = 1.0;
  for (int h = 0; h < kHid; ++h) {
    sb[h + 1] = sig[h];
  }
  double wsq = 0.0;
  double vsq = 0.0;
  for (const auto& row : net.w) {
    for (const double x : row) {
      wsq += x * x;
    }
  }
  for (const auto& row : net.v) {
    for (const double x : row) {
      vsq += x * x;
    }
  }
  const double z_norm = std::sqrt(wsq + vsq);
  for (int k = 0; k < kOut; ++k) {
    double f = 0.0;
    for (int i = 0; i < kHidBar; ++i) {
      f += net.w[static_cast<size_t>(i)][static_cast<size_t>(k)] * sb[i];
    }
    const size_t ks = static_cast<size_t>(k);
    o.f_hat[ks] = f;
    o.tau_earth[ks] = f + p.kv[k] * o.r[ks] + p.kz * (z_norm + p.z_bound) * o.r[ks];
  }
  for (int i = 0; i < kOut; ++i) {
    double t = 0.0;
    for (int k = 0; k < kOut; ++k) {
      t += jac[k][i] * o.tau_earth[static_cast<size_t>(k)];  // Jᵀ
    }
    o.tau_body[static_cast<size_t>(i)] = t;
  }
  // σ̂′ as the full 61×60 matrix: zero row 0 (bias), diag(σ(1−σ)) below.
  static double sp[kHidBar][kHid];
  for (int i = 0; i < kHidBar; ++i) {
    for (int h = 0; h < kHid; ++h) {
      sp[i][h] = (i == h + 1) ? sig[h] * (1.0 - sig[h]) : 0.0;
    }
  }
  double sp_z[kHidBar];  // σ̂′ V̂ᵀ x̄
  for (int i = 0; i < kHidBar; ++i) {
    sp_z[i] = 0.0;
    for (int h = 0; h < kHid; ++h) {
      sp_z[i] += sp[i][h] * zz[h];
    }
  }
  double rn = 0.0;
  for (const double x : o.r) {
    rn += x * x;
  }
  rn = std::sqrt(rn);
  const double f = p.f_gain;
  const double g = p.g_gain;
  const double dt = p.dt_s;
  RefNet next = net;
  for (int i = 0; i < kHidBar; ++i) {
    for (int k = 0; k < kOut; ++k) {
      const size_t is = static_cast<size_t>(i);
      const size_t ks = static_cast<size_t>(k);
      const double w_dot = f * sb[i] * o.r[ks] - variant.sigma_prime_sign * f * sp_z[i] * o.r[ks] -
                           p.kappa * f * rn * net.w[is][ks];
      next.w[is][ks] = net.w[is][ks] + dt * w_dot;
    }
  }
  const WArr& w_for_v = variant.v_law_uses_new_w ? next.w : net.w;
  double w_r[kHidBar];  // Ŵ r
  for (int i = 0; i < kHidBar; ++i) {
    w_r[i] = 0.0;
    for (int k = 0; k < kOut; ++k) {
      w_r[i] += w_for_v[static_cast<size_t>(i)][static_cast<size_t>(k)] * o.r[static_cast<size_t>(k)];
    }
  }
  double spt_w_r[kHid];  // σ̂′ᵀ Ŵ r
  for (int h = 0; h < kHid; ++h) {
    spt_w_r[h] = 0.0;
    for (int i = 0; i < kHidBar; ++i) {
      spt_w_r[h] += sp[i][h] * w_r[i];
    }
  }
  for (int i = 0; i < kIn; ++i) {
    for (int h = 0; h < kHid; ++h) {
      const size_t is = static_cast<size_t>(i);
      const size_t hs = static_cast<size_t>(h);
      // OLD Ŵ inside spt_w_r: both laws at the previous weights.
      const double v_dot = g * xb[i] * spt_w_r[h] - p.kappa * g * rn * net.v[is][hs];
      next.v[is][hs] = net.v[is][hs] + dt * v_dot;
    }
  }
  net = next;
  wsq = 0.0;
  vsq = 0.0;
  for (const auto& row : net.w) {
    for (const double x : row) {
      wsq += x * x;
    }
  }
  for (const auto& row : net.v) {
    for (const double x : row) {
      vsq += x * x;
    }
  }
  o.w_norm = std::sqrt(wsq);
  o.v_norm = std::sqrt(vsq);
  return o;
}

// ---------------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------------
class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

ReferenceSample randomReference(Rng& rng) {
  ReferenceSample s;
  for (int i = 0; i < 3; ++i) {
    s.eta_d[i] = rng.uni(-30.0, 30.0);  // [m]
  }
  s.eta_d[kRoll] = rng.uni(-0.5, 0.5);
  s.eta_d[kPitch] = rng.uni(-0.5, 0.5);
  s.eta_d[kYaw] = rng.uni(-3.1, 3.1);
  for (int i = 0; i < kDof; ++i) {
    s.eta_d_dot[i] = rng.uni(-1.0, 1.0);
    s.eta_d_ddot[i] = rng.uni(-0.5, 0.5);
  }
  return s;
}

Measurement randomMeasurement(Rng& rng, const ReferenceSample& near) {
  Measurement m;
  for (int i = 0; i < kDof; ++i) {
    m.eta[i] = near.eta_d[i] + rng.uni(-2.0, 2.0) * (i < 3 ? 1.0 : 0.2);
    m.nu[i] = rng.uni(-1.0, 1.0) * (i < 3 ? 1.0 : 0.3);
  }
  return m;
}

NnWMatrix randomW(Rng& rng, double range) {
  NnWMatrix w;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    w.data()[i] = rng.uni(-range, range);
  }
  return w;
}

NnVMatrix randomV(Rng& rng, double range) {
  NnVMatrix v;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    v.data()[i] = rng.uni(-range, range);
  }
  return v;
}

// max |a − b| / max(|b|) over all entries.
double relErrW(const NnWMatrix& a, const WArr& b) {
  double diff = 0.0;
  double scale = 0.0;
  for (int i = 0; i < kHidBar; ++i) {
    for (int k = 0; k < kOut; ++k) {
      const double ref = b[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      diff = std::max(diff, std::abs(a(i, k) - ref));
      scale = std::max(scale, std::abs(ref));
    }
  }
  return diff / scale;
}

double relErrV(const NnVMatrix& a, const VArr& b) {
  double diff = 0.0;
  double scale = 0.0;
  for (int i = 0; i < kIn; ++i) {
    for (int h = 0; h < kHid; ++h) {
      const double ref = b[static_cast<std::size_t>(i)][static_cast<std::size_t>(h)];
      diff = std::max(diff, std::abs(a(i, h) - ref));
      scale = std::max(scale, std::abs(ref));
    }
  }
  return diff / scale;
}

double relErr6(const Vector6& a, const Vec6& b) {
  double diff = 0.0;
  double scale = 0.0;
  for (int k = 0; k < kOut; ++k) {
    diff = std::max(diff, std::abs(a[k] - b[static_cast<std::size_t>(k)]));
    scale = std::max(scale, std::abs(b[static_cast<std::size_t>(k)]));
  }
  return scale > 0.0 ? diff / scale : diff;
}

bool bitEqual(const ControllerOutput& a, const ControllerOutput& b) {
  const auto same = [](const Vector6& x, const Vector6& y) {
    return std::memcmp(x.data(), y.data(), sizeof(Scalar) * kDof) == 0;
  };
  return same(a.tau_body, b.tau_body) && same(a.tau_earth, b.tau_earth) && same(a.error, b.error) &&
         same(a.filtered_error, b.filtered_error) && same(a.nn_output, b.nn_output) &&
         std::memcmp(&a.w_norm, &b.w_norm, sizeof(Scalar)) == 0 &&
         std::memcmp(&a.v_norm, &b.v_norm, sizeof(Scalar)) == 0 && a.faults == b.faults;
}

bool allVectorsZero(const ControllerOutput& o) {
  return o.tau_body.isZero(0.0) && o.tau_earth.isZero(0.0) && o.error.isZero(0.0) &&
         o.filtered_error.isZero(0.0) && o.nn_output.isZero(0.0);
}

// ---------------------------------------------------------------------------------------------------
// 1. Tuning laws vs the independent transcription, random weights and inputs, several steps.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, WeightUpdatesMatchIndependentTuningLaws) {
  NnControllerParams p;
  p.kappa = 0.01;  // leakage large enough to matter within a few steps (paper: 0.0005)
  Rng rng(2024U);
  NnController c;
  c.init(p);
  c.setWeights(randomW(rng, 5.0), randomV(rng, 0.3));
  RefNet net = toRef(c.w(), c.v());

  constexpr int kSteps = 25;
  for (int n = 0; n < kSteps; ++n) {
    const ReferenceSample ref = randomReference(rng);
    const Measurement meas = randomMeasurement(rng, ref);
    const RefNet before = net;
    const NnWMatrix w_before = c.w();
    const NnVMatrix v_before = c.v();

    const ControllerOutput out = c.step(ref, meas);
    const RefOut expect = refStep(p, ref, meas, net);

    ASSERT_EQ(out.faults, kFaultNone);
    EXPECT_LT(relErr6(out.error, expect.e), 1e-12) << "step " << n;
    EXPECT_LT(relErr6(out.filtered_error, expect.r), 1e-12) << "step " << n;
    EXPECT_LT(relErr6(out.nn_output, expect.f_hat), 1e-12) << "step " << n;
    EXPECT_LT(relErr6(out.tau_earth, expect.tau_earth), 1e-12) << "step " << n;
    EXPECT_LT(relErr6(out.tau_body, expect.tau_body), 1e-12) << "step " << n;

    // The increments themselves (not only the sums), relative to the largest increment.
    NnWMatrix dw_prod = c.w() - w_before;
    NnVMatrix dv_prod = c.v() - v_before;
    WArr dw_ref{};
    VArr dv_ref{};
    for (std::size_t i = 0; i < kHidBar; ++i) {
      for (std::size_t k = 0; k < kOut; ++k) {
        dw_ref[i][k] = net.w[i][k] - before.w[i][k];
      }
    }
    for (std::size_t i = 0; i < kIn; ++i) {
      for (std::size_t h = 0; h < kHid; ++h) {
        dv_ref[i][h] = net.v[i][h] - before.v[i][h];
      }
    }
    EXPECT_LT(relErrW(dw_prod, dw_ref), 1e-12) << "ΔŴ, step " << n;
    EXPECT_LT(relErrV(dv_prod, dv_ref), 1e-12) << "ΔV̂, step " << n;
    EXPECT_LT(relErrW(c.w(), net.w), 1e-12) << "Ŵ, step " << n;
    EXPECT_LT(relErrV(c.v(), net.v), 1e-12) << "V̂, step " << n;
    EXPECT_NEAR(out.w_norm, expect.w_norm, 1e-12 * expect.w_norm);
    EXPECT_NEAR(out.v_norm, expect.v_norm, 1e-12 * expect.v_norm);
    // These inputs give O(1) weight changes per step, a map that amplifies round-off (~10× per few
    // steps); restart the reference from the controller's weights so every step is checked at 1e-12.
    net = toRef(c.w(), c.v());
  }
}

// Tracking-sized inputs (errors of centimetres, slow rates) over 200 steps without re-synchronising:
// the accumulated weights still agree with the plain-loop laws to round-off.
TEST(NnControllerTest, WeightsFollowIndependentTuningLawsOverManyTrackingSizedSteps) {
  NnControllerParams p;
  Rng rng(2025U);
  NnController c;
  c.init(p);
  c.setWeights(randomW(rng, 1.0), c.v());
  RefNet net = toRef(c.w(), c.v());
  ReferenceSample ref = randomReference(rng);
  for (int n = 0; n < 200; ++n) {
    Measurement meas;
    for (int k = 0; k < kDof; ++k) {
      meas.eta[k] = ref.eta_d[k] + rng.uni(-0.05, 0.05);
      meas.nu[k] = rng.uni(-0.1, 0.1);
    }
    const ControllerOutput out = c.step(ref, meas);
    const RefOut expect = refStep(p, ref, meas, net);
    ASSERT_EQ(out.faults, kFaultNone);
    ASSERT_LT(relErr6(out.tau_earth, expect.tau_earth), 1e-12) << "step " << n;
    ASSERT_LT(relErrW(c.w(), net.w), 1e-12) << "step " << n;
    ASSERT_LT(relErrV(c.v(), net.v), 1e-12) << "step " << n;
    for (int k = 0; k < kDof; ++k) {
      ref.eta_d[k] += 0.001 * ref.eta_d_dot[k];
    }
  }
}

// The comparison above has the power to see a wrong law: a flipped σ′ term, a dropped leakage or a V̂
// law that uses the new Ŵ each move the increments by far more than the 1e-12 tolerance.
TEST(NnControllerTest, ComparisonDetectsWrongVariantsOfTheLaws) {
  NnControllerParams p;
  p.kappa = 0.01;
  Rng rng(7U);
  const NnWMatrix w0 = randomW(rng, 5.0);
  const NnVMatrix v0 = randomV(rng, 0.3);
  const ReferenceSample ref = randomReference(rng);
  const Measurement meas = randomMeasurement(rng, ref);
  const RefNet start = toRef(w0, v0);

  RefNet good = start;
  static_cast<void>(refStep(p, ref, meas, good));
  RefNet flipped = start;
  static_cast<void>(refStep(p, ref, meas, flipped, RefVariant{-1.0, false}));
  RefNet new_w = start;
  static_cast<void>(refStep(p, ref, meas, new_w, RefVariant{1.0, true}));
  NnControllerParams p_no_leak = p;
  p_no_leak.kappa = 0.0;
  RefNet no_leak = start;
  static_cast<void>(refStep(p_no_leak, ref, meas, no_leak));

  const auto w_of = [](const RefNet& n) {
    NnWMatrix m;
    for (int i = 0; i < kHidBar; ++i) {
      for (int k = 0; k < kOut; ++k) {
        m(i, k) = n.w[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      }
    }
    return m;
  };
  const auto v_of = [](const RefNet& n) {
    NnVMatrix m;
    for (int i = 0; i < kIn; ++i) {
      for (int h = 0; h < kHid; ++h) {
        m(i, h) = n.v[static_cast<std::size_t>(i)][static_cast<std::size_t>(h)];
      }
    }
    return m;
  };
  const NnWMatrix dw_good = w_of(good) - w0;
  EXPECT_GT((w_of(flipped) - w_of(good)).cwiseAbs().maxCoeff(), 1e-6 * dw_good.cwiseAbs().maxCoeff());
  EXPECT_GT((w_of(no_leak) - w_of(good)).cwiseAbs().maxCoeff(), 1e-6 * dw_good.cwiseAbs().maxCoeff());
  const NnVMatrix dv_good = v_of(good) - v0;
  EXPECT_GT((v_of(new_w) - v_of(good)).cwiseAbs().maxCoeff(), 1e-6 * dv_good.cwiseAbs().maxCoeff());
}

// ---------------------------------------------------------------------------------------------------
// 2. F = G = 0: weights frozen, τ_η = Ŵᵀσ̄ + Kv r + Kz(‖Ẑ‖ + Z_B) r; with Ŵ = 0 exactly PD + robust.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, ZeroLearningRatesReduceToPdPlusRobustPlusFixedNet) {
  NnControllerParams p;
  p.f_gain = 0.0;
  p.g_gain = 0.0;
  Rng rng(11U);
  NnController c;
  c.init(p);
  const NnWMatrix w0 = randomW(rng, 5.0);
  const NnVMatrix v0 = randomV(rng, 0.3);
  c.setWeights(w0, v0);
  RefNet net = toRef(w0, v0);
  for (int n = 0; n < 10; ++n) {
    const ReferenceSample ref = randomReference(rng);
    const Measurement meas = randomMeasurement(rng, ref);
    const ControllerOutput out = c.step(ref, meas);
    const RefOut expect = refStep(p, ref, meas, net);
    ASSERT_EQ(out.faults, kFaultNone);
    EXPECT_TRUE(c.w() == w0) << "Ŵ changed with F = 0, step " << n;
    EXPECT_TRUE(c.v() == v0) << "V̂ changed with G = 0, step " << n;
    EXPECT_LT(relErr6(out.tau_earth, expect.tau_earth), 1e-12);
    EXPECT_LT(relErr6(out.nn_output, expect.f_hat), 1e-12);
    // And the robust gain uses ‖Ẑ‖_F = √(‖Ŵ‖² + ‖V̂‖²) of the (constant) weights.
    const Scalar z_norm = std::sqrt(w0.squaredNorm() + v0.squaredNorm());
    const Vector6 robust = p.kz * (z_norm + p.z_bound) * out.filtered_error;
    const Vector6 rebuilt = out.nn_output + p.kv.cwiseProduct(out.filtered_error) + robust;
    EXPECT_LT((out.tau_earth - rebuilt).norm(), 1e-12 * out.tau_earth.norm());
  }
}

TEST(NnControllerTest, ZeroLearningRatesAndZeroOutputLayerIsExactlyPdPlusRobustTerm) {
  NnControllerParams p;
  p.f_gain = 0.0;
  p.g_gain = 0.0;
  p.init_v_range = 0.0;
  p.init_w_range = 0.0;
  NnController c;
  c.init(p);
  Rng rng(12U);
  for (int n = 0; n < 10; ++n) {
    const ReferenceSample ref = randomReference(rng);
    const Measurement meas = randomMeasurement(rng, ref);
    const ControllerOutput out = c.step(ref, meas);
    const Vector6& r = out.filtered_error;
    for (int k = 0; k < kDof; ++k) {
      // ‖Ẑ‖ = 0: τ_η = Kv r + Kz Z_B r, bit for bit; f̂ = 0.
      EXPECT_EQ(out.tau_earth[k], p.kv[k] * r[k] + (p.kz * (0.0 + p.z_bound)) * r[k]);
      EXPECT_EQ(out.nn_output[k], 0.0);
    }
    EXPECT_TRUE(c.w().isZero(0.0));
    EXPECT_TRUE(c.v().isZero(0.0));
  }
  // Also with a random (fixed) hidden layer and Ŵ = 0: the NN part vanishes, ‖Ẑ‖ = ‖V̂‖.
  const NnVMatrix v0 = randomV(rng, 0.3);
  c.setWeights(NnWMatrix::Zero(), v0);
  const ReferenceSample ref = randomReference(rng);
  const ControllerOutput out = c.step(ref, randomMeasurement(rng, ref));
  const Vector6 pd_robust =
      p.kv.cwiseProduct(out.filtered_error) + p.kz * (v0.norm() + p.z_bound) * out.filtered_error;
  EXPECT_TRUE(out.nn_output.isZero(0.0));
  EXPECT_LT((out.tau_earth - pd_robust).norm(), 1e-14 * pd_robust.norm());
  EXPECT_TRUE(c.v() == v0);
}

// ---------------------------------------------------------------------------------------------------
// 3. Bias rows, the σ̂′ zero row, shapes.
// ---------------------------------------------------------------------------------------------------
static_assert(NnWMatrix::RowsAtCompileTime == 61 && NnWMatrix::ColsAtCompileTime == 6, "Ŵ is 61×6");
static_assert(NnVMatrix::RowsAtCompileTime == 31 && NnVMatrix::ColsAtCompileTime == 60, "V̂ is 31×60");
static_assert(NnInputBarVector::RowsAtCompileTime == 31 && NnHiddenBarVector::RowsAtCompileTime == 61);
static_assert(kNnBlockEtaDDot == 0 && kNnBlockEtaDDdot == 6 && kNnBlockEtaD == 12 && kNnBlockEtaDot == 18 &&
              kNnBlockEta == 24);

TEST(NnControllerTest, BiasRowOfWGetsFTimesOneTimesRAndNoSigmaPrimeTerm) {
  NnControllerParams p;
  p.kappa = 0.0;
  p.init_w_range = 0.0;  // Ŵ = 0: the increment of row 0 is exactly dt·F·1·rᵀ
  NnController c;
  c.init(p);
  Rng rng(21U);
  const ReferenceSample ref = randomReference(rng);
  const ControllerOutput out = c.step(ref, randomMeasurement(rng, ref));
  for (int k = 0; k < kDof; ++k) {
    EXPECT_DOUBLE_EQ(c.w()(0, k), p.dt_s * p.f_gain * 1.0 * out.filtered_error[k]);
  }

  // With leakage and non-zero Ŵ: ΔŴ(0,k) = dt·F·(r_k − κ‖r‖Ŵ(0,k)).
  NnControllerParams pl;
  pl.kappa = 0.02;
  NnController cl;
  cl.init(pl);
  const NnWMatrix w0 = randomW(rng, 5.0);
  cl.setWeights(w0, randomV(rng, 0.3));
  const ControllerOutput outl = cl.step(ref, randomMeasurement(rng, ref));
  const Scalar rn = outl.filtered_error.norm();
  for (int k = 0; k < kDof; ++k) {
    const Scalar expected = pl.dt_s * pl.f_gain * (outl.filtered_error[k] - pl.kappa * rn * w0(0, k));
    EXPECT_NEAR(cl.w()(0, k) - w0(0, k), expected, 1e-12 * std::abs(expected) + 1e-15);
  }
}

TEST(NnControllerTest, BiasRowOfVUpdatesWithUnitInputAndOnlyHiddenRowsOfWFeedBack) {
  NnControllerParams p;
  p.kappa = 0.0;
  NnController c;
  c.init(p);
  Rng rng(22U);
  NnWMatrix w0 = randomW(rng, 1.0);
  w0.row(0).setConstant(1e3);  // a huge bias row: if it leaked into σ̂′ᵀŴr, ΔV̂ would show it
  const NnVMatrix v0 = randomV(rng, 0.3);
  c.setWeights(w0, v0);
  const ReferenceSample ref = randomReference(rng);
  const Measurement meas = randomMeasurement(rng, ref);
  const ControllerOutput out = c.step(ref, meas);
  const Vector6& r = out.filtered_error;

  // Rebuild x̄ and σ by hand.
  std::array<double, kIn> xb{};
  xb[0] = 1.0;
  const Vector6 eta_dot = jacobian(meas.eta) * meas.nu;
  for (int i = 0; i < kDof; ++i) {
    xb[static_cast<std::size_t>(1 + i)] = ref.eta_d_dot[i] * p.input_scale[i];
    xb[static_cast<std::size_t>(7 + i)] = ref.eta_d_ddot[i] * p.input_scale[6 + i];
    xb[static_cast<std::size_t>(13 + i)] = ref.eta_d[i] * p.input_scale[12 + i];
    xb[static_cast<std::size_t>(19 + i)] = eta_dot[i] * p.input_scale[18 + i];
    xb[static_cast<std::size_t>(25 + i)] = meas.eta[i] * p.input_scale[24 + i];
  }
  for (int h = 0; h < kHid; ++h) {
    double z = 0.0;
    for (int i = 0; i < kIn; ++i) {
      z += v0(i, h) * xb[static_cast<std::size_t>(i)];
    }
    const double s = 1.0 / (1.0 + std::exp(-z));
    double w_r = 0.0;  // row h + 1 of Ŵ (hidden unit h), never row 0
    for (int k = 0; k < kDof; ++k) {
      w_r += w0(h + 1, k) * r[k];
    }
    const double dv0 = p.dt_s * p.g_gain * 1.0 * (s * (1.0 - s) * w_r);  // x̄₀ = 1
    EXPECT_NEAR(c.v()(0, h) - v0(0, h), dv0, 1e-12 * std::abs(dv0) + 1e-16) << "h = " << h;
    // Every other input row is the same increment times x̄_i (κ = 0).
    for (int i = 1; i < kIn; ++i) {
      EXPECT_NEAR(c.v()(i, h) - v0(i, h), xb[static_cast<std::size_t>(i)] * dv0,
                  1e-12 * std::abs(dv0) + 1e-15);
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// 4. Angle wrapping of roll and yaw errors; pitch and positions are not wrapped.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, RollAndYawErrorsWrapAcrossPiPitchAndPositionsDoNot) {
  NnController c;
  ReferenceSample ref;
  Measurement meas;
  ref.eta_d << 100.0, 0.0, 0.0, kPi - 0.01, 2.0, kPi - 0.01;
  meas.eta << -100.0, 0.0, 0.0, -kPi + 0.01, -2.0, -kPi + 0.01;
  const ControllerOutput out = c.step(ref, meas);
  EXPECT_NEAR(out.error[kRoll], -0.02, 1e-12);
  EXPECT_NEAR(out.error[kYaw], -0.02, 1e-12);
  EXPECT_DOUBLE_EQ(out.error[kPitch], 4.0);  // not 4 − 2π
  EXPECT_DOUBLE_EQ(out.error[kX], 200.0);
  // r uses the wrapped error (ė = η̇d − Jν = 0 here): r = Λ e.
  EXPECT_NEAR(out.filtered_error[kYaw], 5.0 * -0.02, 1e-11);
  EXPECT_NEAR(out.filtered_error[kRoll], 5.0 * -0.02, 1e-11);

  ref.eta_d[kYaw] = -kPi + 0.01;
  meas.eta[kYaw] = kPi - 0.01;
  EXPECT_NEAR(c.step(ref, meas).error[kYaw], 0.02, 1e-12);
}

// ---------------------------------------------------------------------------------------------------
// 5. Non-finite inputs and outputs.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, NonFiniteInputGivesFaultZeroOutputAndLeavesWeights) {
  NnControllerParams p;
  p.init_w_range = 1.0;
  Rng rng(31U);
  const ReferenceSample good_ref = randomReference(rng);
  const Measurement good_meas = randomMeasurement(rng, good_ref);

  struct Case {
    const char* what;
    ReferenceSample ref;
    Measurement meas;
  };
  std::array<Case, 5> cases{};
  for (auto& cs : cases) {
    cs.ref = good_ref;
    cs.meas = good_meas;
  }
  cases[0].what = "NaN in eta";
  cases[0].meas.eta[kX] = kNan;
  cases[1].what = "Inf in eta_d";
  cases[1].ref.eta_d[kYaw] = kInf;
  cases[2].what = "NaN in nu";
  cases[2].meas.nu[kRoll] = kNan;
  cases[3].what = "-Inf in eta_d_ddot";
  cases[3].ref.eta_d_ddot[kZ] = -kInf;
  cases[4].what = "NaN in eta_d_dot";
  cases[4].ref.eta_d_dot[kY] = kNan;

  for (const Case& cs : cases) {
    NnController c;
    c.init(p);
    static_cast<void>(c.step(good_ref, good_meas));  // weights moved once: not just the seed
    const NnWMatrix w_before = c.w();
    const NnVMatrix v_before = c.v();
    const ControllerOutput bad = c.step(cs.ref, cs.meas);
    EXPECT_EQ(bad.faults, static_cast<std::uint32_t>(kFaultNonFiniteInput)) << cs.what;
    EXPECT_TRUE(allVectorsZero(bad)) << cs.what;
    EXPECT_TRUE(c.w() == w_before) << cs.what;
    EXPECT_TRUE(c.v() == v_before) << cs.what;
    EXPECT_DOUBLE_EQ(bad.w_norm, w_before.norm()) << cs.what;  // telemetry still reports the held weights

    const ControllerOutput again = c.step(good_ref, good_meas);
    EXPECT_EQ(again.faults, kFaultNone) << cs.what;
    EXPECT_TRUE(again.tau_body.allFinite()) << cs.what;
    EXPECT_GT(again.tau_body.norm(), 0.0) << cs.what;
    EXPECT_FALSE(c.w() == w_before) << cs.what << ": learning resumes";
  }
}

TEST(NnControllerTest, UpdateOverflowGivesOutputFaultAndKeepsLastFiniteWeights) {
  NnControllerParams p;
  p.f_gain = 1e300;  // dt·F·r overflows for a large error
  NnController c;
  c.init(p);
  ReferenceSample ref;
  Measurement meas;
  ref.eta_d[kX] = 1e9;  // [m], absurd but finite: τ itself is finite (~1e12 N)
  const NnWMatrix w_before = c.w();
  const NnVMatrix v_before = c.v();
  const ControllerOutput out = c.step(ref, meas);
  EXPECT_EQ(out.faults, static_cast<std::uint32_t>(kFaultNonFiniteOutput));
  EXPECT_TRUE(allVectorsZero(out));
  EXPECT_TRUE(c.w() == w_before);
  EXPECT_TRUE(c.v() == v_before);

  // r = 0 (on the trajectory): no update is needed, the step is clean again.
  const ControllerOutput ok = c.step(ReferenceSample{}, Measurement{});
  EXPECT_EQ(ok.faults, kFaultNone);
  EXPECT_TRUE(ok.tau_body.allFinite());
}

TEST(NnControllerTest, OverflowingTauGivesOutputFaultInBothModes) {
  NnController c;
  NnWMatrix huge = NnWMatrix::Constant(1e307);  // f̂ = Ŵᵀσ̄ overflows
  c.setWeights(huge, c.v());
  ReferenceSample ref;
  const ControllerOutput out = c.step(ref, Measurement{});
  EXPECT_EQ(out.faults, static_cast<std::uint32_t>(kFaultNonFiniteOutput));
  EXPECT_TRUE(allVectorsZero(out));
  EXPECT_TRUE(c.w() == huge);

  NnControllerParams pd;
  pd.mode = ControllerMode::kPd;
  NnController c_pd;
  c_pd.init(pd);
  ref.eta_d[kX] = 1e308;
  Measurement meas;
  meas.eta[kX] = -1e308;  // e = ηd − η overflows to +inf
  const ControllerOutput out_pd = c_pd.step(ref, meas);
  EXPECT_EQ(out_pd.faults, static_cast<std::uint32_t>(kFaultNonFiniteOutput));
  EXPECT_TRUE(allVectorsZero(out_pd));
}

TEST(NnControllerTest, SetWeightsRejectsNonFiniteWeights) {
  NnController c;
  const NnWMatrix w0 = c.w();
  const NnVMatrix v0 = c.v();
  NnVMatrix bad = v0;
  bad(3, 7) = kNan;
  c.setWeights(NnWMatrix::Ones(), bad);
  EXPECT_TRUE(c.w() == w0);
  EXPECT_TRUE(c.v() == v0);
}

// ---------------------------------------------------------------------------------------------------
// Projection onto ‖Ẑ‖_F ≤ limit.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, WeightNormProjectionScalesBothLayersOntoTheBall) {
  NnControllerParams p;
  p.weight_norm_limit = 2.0;  // below ‖V̂(0)‖ ≈ 0.5·√(1860/3) ≈ 12.4
  NnControllerParams free_params = p;
  free_params.weight_norm_limit = 0.0;
  NnController c;
  NnController free_run;
  c.init(p);
  free_run.init(free_params);
  Rng rng(41U);
  const ReferenceSample ref = randomReference(rng);
  const Measurement meas = randomMeasurement(rng, ref);
  const ControllerOutput out = c.step(ref, meas);
  const ControllerOutput free_out = free_run.step(ref, meas);
  EXPECT_EQ(out.faults, static_cast<std::uint32_t>(kFaultWeightNorm));
  EXPECT_TRUE(bitEqual(ControllerOutput{out.tau_body, out.tau_earth, out.error, out.filtered_error,
                                        out.nn_output, 0.0, 0.0, 0U},
                       ControllerOutput{free_out.tau_body, free_out.tau_earth, free_out.error,
                                        free_out.filtered_error, free_out.nn_output, 0.0, 0.0, 0U}))
      << "this step's τ is computed before the projection";
  const Scalar z_norm = std::sqrt(c.w().squaredNorm() + c.v().squaredNorm());
  EXPECT_NEAR(z_norm, 2.0, 1e-12);
  EXPECT_NEAR(std::hypot(out.w_norm, out.v_norm), 2.0, 1e-12);
  // Same direction as the unprojected update: one common factor.
  const Scalar factor = 2.0 / std::sqrt(free_run.w().squaredNorm() + free_run.v().squaredNorm());
  EXPECT_LT((c.w() - factor * free_run.w()).norm(), 1e-12);
  EXPECT_LT((c.v() - factor * free_run.v()).norm(), 1e-12);
  // Off by default: no flag.
  EXPECT_EQ(free_out.faults, kFaultNone);
}

// ---------------------------------------------------------------------------------------------------
// 6. PD mode, initialisation, determinism, reset.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, PdModeIsExactlyKvTimesRAndLeavesWeights) {
  NnControllerParams p;
  p.mode = ControllerMode::kPd;
  p.init_w_range = 1.0;
  NnController c;
  c.init(p);
  const NnWMatrix w0 = c.w();
  const NnVMatrix v0 = c.v();
  Rng rng(51U);
  NnControllerParams p_nn = p;
  p_nn.mode = ControllerMode::kNn;
  for (int n = 0; n < 20; ++n) {
    const ReferenceSample ref = randomReference(rng);
    const Measurement meas = randomMeasurement(rng, ref);
    const ControllerOutput out = c.step(ref, meas);
    RefNet scratch = toRef(w0, v0);
    const RefOut expect = refStep(p_nn, ref, meas, scratch);  // only e and r are used
    ASSERT_EQ(out.faults, kFaultNone);
    EXPECT_LT(relErr6(out.filtered_error, expect.r), 1e-12);
    for (int k = 0; k < kDof; ++k) {
      EXPECT_EQ(out.tau_earth[k], p.kv[k] * out.filtered_error[k]);
    }
    EXPECT_TRUE(out.nn_output.isZero(0.0));
  }
  EXPECT_TRUE(c.w() == w0);
  EXPECT_TRUE(c.v() == v0);
}

TEST(NnControllerTest, DefaultInitIsSeededBoundedAsymmetricAndBumpless) {
  NnController c;
  const NnControllerParams& p = c.params();
  EXPECT_TRUE(NnController::paramsValid(p));
  EXPECT_TRUE(c.w().isZero(0.0));  // Ŵ(0) = 0
  EXPECT_LE(c.v().cwiseAbs().maxCoeff(), p.init_v_range);
  EXPECT_GT(c.v().cwiseAbs().maxCoeff(), 0.9 * p.init_v_range);
  // Hidden units differ from each other (no two columns of V̂ equal).
  for (Eigen::Index a = 0; a < kNnHidden; ++a) {
    for (Eigen::Index b = a + 1; b < kNnHidden; ++b) {
      ASSERT_FALSE(c.v().col(a) == c.v().col(b));
    }
  }
  Rng rng(61U);
  const ReferenceSample ref = randomReference(rng);
  const ControllerOutput first = c.step(ref, randomMeasurement(rng, ref));
  EXPECT_TRUE(first.nn_output.isZero(0.0)) << "bumpless: f̂ = 0 on the first step";
  // Defaults chosen in NnParams.hpp.
  EXPECT_EQ(p.kz, 0.01);
  EXPECT_EQ(p.z_bound, 100.0);
  EXPECT_EQ(p.input_scale[kNnBlockEtaD + kX], 0.1);
  EXPECT_EQ(p.input_scale[kNnBlockEta + kZ], 0.1);
  EXPECT_EQ(p.input_scale[kNnBlockEta + kYaw], 1.0);
  EXPECT_EQ(p.input_scale[kNnBlockEtaDot + kX], 1.0);
}

TEST(NnControllerTest, SameSeedIsBitIdenticalOver1000StepsDifferentSeedDiffers) {
  NnControllerParams p;
  p.seed = 0xC0FFEEU;
  NnController a;
  NnController b;
  a.init(p);
  b.init(p);
  for (int n = 0; n < 1000; ++n) {
    const Scalar t = 0.001 * n;  // [s]
    ReferenceSample ref;
    Measurement meas;
    for (int k = 0; k < kDof; ++k) {
      ref.eta_d[k] = (k < 3 ? 10.0 : 0.3) * std::sin(0.5 * t + k);
      ref.eta_d_dot[k] = (k < 3 ? 5.0 : 0.15) * std::cos(0.5 * t + k);
      ref.eta_d_ddot[k] = -(k < 3 ? 2.5 : 0.075) * std::sin(0.5 * t + k);
      meas.eta[k] = 0.9 * ref.eta_d[k];
      meas.nu[k] = 0.1 * std::cos(t + k);
    }
    const ControllerOutput oa = a.step(ref, meas);
    const ControllerOutput ob = b.step(ref, meas);
    ASSERT_TRUE(bitEqual(oa, ob)) << "step " << n;
  }
  EXPECT_TRUE(a.w() == b.w());
  EXPECT_TRUE(a.v() == b.v());

  NnControllerParams q = p;
  q.seed = p.seed + 1U;
  NnController d;
  d.init(q);
  NnController e;
  e.init(p);
  EXPECT_FALSE(d.v() == e.v());
  EXPECT_GT(((d.v() - e.v()).array() != 0.0).count(), NnVMatrix::SizeAtCompileTime * 99 / 100);
}

TEST(NnControllerTest, ResetRestoresTheSeededWeights) {
  NnControllerParams p;
  p.init_w_range = 0.2;
  NnController c;
  c.init(p);
  const NnWMatrix w0 = c.w();
  const NnVMatrix v0 = c.v();
  Rng rng(71U);
  for (int n = 0; n < 50; ++n) {
    const ReferenceSample ref = randomReference(rng);
    static_cast<void>(c.step(ref, randomMeasurement(rng, ref)));
  }
  ASSERT_FALSE(c.w() == w0);
  c.reset();
  EXPECT_TRUE(c.w() == w0);
  EXPECT_TRUE(c.v() == v0);
}

TEST(NnControllerTest, ParamsValidRejectsBadValues) {
  NnControllerParams p;
  EXPECT_TRUE(NnController::paramsValid(p));
  NnControllerParams bad = p;
  bad.kv[2] = -1.0;
  EXPECT_FALSE(NnController::paramsValid(bad));
  bad = p;
  bad.dt_s = 0.0;
  EXPECT_FALSE(NnController::paramsValid(bad));
  bad = p;
  bad.f_gain = kNan;
  EXPECT_FALSE(NnController::paramsValid(bad));
  bad = p;
  bad.input_scale[4] = kInf;
  EXPECT_FALSE(NnController::paramsValid(bad));
}

// ---------------------------------------------------------------------------------------------------
// 7. Body-frame wrench τ = J(η)ᵀ τ_η.
// ---------------------------------------------------------------------------------------------------
TEST(NnControllerTest, BodyWrenchIsJacobianTransposeTimesEarthWrench) {
  for (const ControllerMode mode : {ControllerMode::kNn, ControllerMode::kPd}) {
    NnControllerParams p;
    p.mode = mode;
    NnController c;
    c.init(p);
    Rng rng(81U);
    for (int n = 0; n < 10; ++n) {
      const ReferenceSample ref = randomReference(rng);
      Measurement meas = randomMeasurement(rng, ref);
      meas.eta[kRoll] = 0.4;
      meas.eta[kPitch] = -0.3;
      meas.eta[kYaw] = 2.0 + 0.1 * n;
      const ControllerOutput out = c.step(ref, meas);
      const Matrix6 jm = jacobian(meas.eta);
      for (int i = 0; i < kDof; ++i) {
        double t = 0.0;
        for (int k = 0; k < kDof; ++k) {
          t += jm(k, i) * out.tau_earth[k];
        }
        EXPECT_NEAR(out.tau_body[i], t, 1e-12 * out.tau_earth.norm());
      }
      // Force rows: the body force is the earth force rotated back (Rᵀ), same magnitude.
      EXPECT_NEAR(out.tau_body.head<3>().norm(), out.tau_earth.head<3>().norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace auv::core
