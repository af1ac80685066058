// NnController.cpp — see NnController.hpp for the equations, guards and cost.
#include "core/nn/NnController.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/Kinematics.hpp"
#include "core/nn/PortableExp.hpp"
#include "core/nn/SplitMix64.hpp"

namespace auv::core {
namespace {

/// aᵀb summed in index order (a fixed order: the same bits on every target).
template <typename A, typename B>
[[nodiscard]] Scalar dotInOrder(const A& a, const B& b) {
  Scalar sum = a[0] * b[0];
  for (Eigen::Index i = 1; i < a.size(); ++i) {
    sum += a[i] * b[i];
  }
  return sum;
}

[[nodiscard]] bool inputsFinite(const ReferenceSample& ref, const Measurement& meas) {
  return ref.eta_d.allFinite() && ref.eta_d_dot.allFinite() && ref.eta_d_ddot.allFinite() &&
         meas.eta.allFinite() && meas.nu.allFinite();
}

[[nodiscard]] bool nonNegativeFinite(Scalar value) {
  return std::isfinite(value) && value >= 0.0;
}

}  // namespace

NnController::NnController() {
  init(NnControllerParams{});
}

void NnController::init(const NnControllerParams& params) {
  params_ = params;
  reset();
}

void NnController::reset() {
  SplitMix64 rng(params_.seed);
  NnVMatrix& v = v_;
  NnWMatrix& w = w_;
  // V̂ first, column-major, so V̂(0) does not depend on whether Ŵ is randomised.
  if (params_.init_v_range > 0.0) {
    for (Eigen::Index j = 0; j < kNnHidden; ++j) {
      for (Eigen::Index i = 0; i < kNnInputsBar; ++i) {
        v(i, j) = rng.uniformSymmetric(params_.init_v_range);
      }
    }
  } else {
    v.setZero();
  }
  if (params_.init_w_range > 0.0) {
    for (Eigen::Index k = 0; k < kDof; ++k) {
      for (Eigen::Index i = 0; i < kNnHiddenBar; ++i) {
        w(i, k) = rng.uniformSymmetric(params_.init_w_range);
      }
    }
  } else {
    w.setZero();
  }
  refreshNorms();
}

const NnWMatrix& NnController::w() const {
  return w_;
}

const NnVMatrix& NnController::v() const {
  return v_;
}

void NnController::setWeights(const NnWMatrix& w, const NnVMatrix& v) {
  if (!w.allFinite() || !v.allFinite()) {
    return;  // rejected: keep the current (finite) weights
  }
  w_ = w;
  v_ = v;
  refreshNorms();
}

const NnControllerParams& NnController::params() const {
  return params_;
}

bool NnController::paramsValid(const NnControllerParams& p) {
  const bool mode_ok = p.mode == ControllerMode::kNn || p.mode == ControllerMode::kPd;
  const bool vectors_ok = p.kv.allFinite() && (p.kv.array() >= 0.0).all() && p.lambda.allFinite() &&
                          (p.lambda.array() >= 0.0).all() && p.input_scale.allFinite() &&
                          p.inertia_scale.allFinite() && (p.inertia_scale.array() > 0.0).all();
  const bool scalars_ok = nonNegativeFinite(p.f_gain) && nonNegativeFinite(p.g_gain) &&
                          nonNegativeFinite(p.kappa) && nonNegativeFinite(p.kz) &&
                          nonNegativeFinite(p.z_bound) && nonNegativeFinite(p.init_v_range) &&
                          nonNegativeFinite(p.init_w_range) && nonNegativeFinite(p.weight_norm_limit) &&
                          std::isfinite(p.dt_s) && p.dt_s > 0.0;
  return mode_ok && vectors_ok && scalars_ok;
}

void NnController::refreshNorms() {
  w_sq_norm_ = w_.squaredNorm();
  v_sq_norm_ = v_.squaredNorm();
}

ControllerOutput NnController::step(const ReferenceSample& ref, const Measurement& meas) {
  // Fault result: every vector zero, norms of the held weights, the fault bit.
  const auto fault_output = [this](std::uint32_t fault) {
    ControllerOutput fo;
    fo.w_norm = std::sqrt(w_sq_norm_);
    fo.v_norm = std::sqrt(v_sq_norm_);
    fo.faults = fault;
    return fo;
  };

  if (!inputsFinite(ref, meas)) {
    return fault_output(kFaultNonFiniteInput);
  }

  // Errors (earth-fixed). η̇ = J(η)ν (Fossen).
  const Matrix6J j = jacobian(meas.eta);
  Vector6 eta_dot;
  eta_dot.noalias() = j * meas.nu;
  const Vector6 e = trackingError(ref.eta_d, meas.eta);
  const Vector6 e_dot = ref.eta_d_dot - eta_dot;
  const Vector6 r = e_dot + params_.lambda.cwiseProduct(e);

  ControllerOutput out;
  out.error = e;
  out.filtered_error = r;

  if (params_.mode == ControllerMode::kPd) {
    out.tau_earth = params_.inertia_scale.cwiseProduct(params_.kv.cwiseProduct(r));
    out.tau_body.noalias() = j.transpose() * out.tau_earth;
    if (!out.tau_body.allFinite() || !out.tau_earth.allFinite()) {
      return fault_output(kFaultNonFiniteOutput);
    }
    out.w_norm = std::sqrt(w_sq_norm_);
    out.v_norm = std::sqrt(v_sq_norm_);
    return out;
  }

  // ---- Forward pass with the previous step's weights ----
  NnWMatrix& w = w_;
  NnVMatrix& v = v_;
  NnInputBarVector x_bar;
  x_bar[0] = 1.0;  // bias input
  x_bar.segment<kDof>(1 + kNnBlockEtaDDot) = ref.eta_d_dot;
  x_bar.segment<kDof>(1 + kNnBlockEtaDDdot) = ref.eta_d_ddot;
  x_bar.segment<kDof>(1 + kNnBlockEtaD) = ref.eta_d;
  x_bar.segment<kDof>(1 + kNnBlockEtaDot) = eta_dot;
  x_bar.segment<kDof>(1 + kNnBlockEta) = meas.eta;
  x_bar.tail<kNnInputs>().array() *= params_.input_scale.array();

  // z = V̂ᵀx̄. Every z_h is summed over the inputs in index order, row by row of V̂ (stored row-major): the
  // order of every sum is fixed here, so the bits are the same on every target, and the inner loop is
  // element-wise (the compiler may vectorise it without reordering a sum).
  // Blocks of kZBlock hidden units: their running sums stay in registers over the 31 inputs.
  NnHiddenVector z;
  constexpr Eigen::Index kZBlock = 12;
  static_assert(kNnHidden % kZBlock == 0);
  for (Eigen::Index h0 = 0; h0 < kNnHidden; h0 += kZBlock) {
    std::array<Scalar, kZBlock> acc{};
    for (Eigen::Index t = 0; t < kZBlock; ++t) {
      acc[static_cast<std::size_t>(t)] = v(0, h0 + t) * x_bar[0];
    }
    for (Eigen::Index i = 1; i < kNnInputsBar; ++i) {
      const Scalar xi = x_bar[i];
      for (Eigen::Index t = 0; t < kZBlock; ++t) {
        acc[static_cast<std::size_t>(t)] += v(i, h0 + t) * xi;
      }
    }
    for (Eigen::Index t = 0; t < kZBlock; ++t) {
      z[h0 + t] = acc[static_cast<std::size_t>(t)];
    }
  }
  NnHiddenBarVector sigma_bar;
  sigma_bar[0] = 1.0;  // bias unit
  portableLogistic<kNnHidden>(z.data(),
                              sigma_bar.data() + 1);  // no libm call: vectorises, same bits everywhere
  // f̂ = Ŵᵀσ̄, summed over the hidden units in index order (six running sums).
  Vector6 f_hat;
  for (Eigen::Index k = 0; k < kDof; ++k) {
    f_hat[k] = w(0, k) * sigma_bar[0];
  }
  for (Eigen::Index i = 1; i < kNnHiddenBar; ++i) {
    const Scalar si = sigma_bar[i];
    for (Eigen::Index k = 0; k < kDof; ++k) {
      f_hat[k] += w(i, k) * si;
    }
  }

  const Scalar z_norm = std::sqrt(w_sq_norm_ + v_sq_norm_);  // ‖Ẑ‖_F of the previous weights
  const Scalar robust_gain = params_.kz * (z_norm + params_.z_bound);
  out.tau_earth = params_.inertia_scale.cwiseProduct(f_hat + params_.kv.cwiseProduct(r) + robust_gain * r);
  out.tau_body.noalias() = j.transpose() * out.tau_earth;
  out.nn_output = params_.inertia_scale.cwiseProduct(f_hat);
  if (!out.tau_body.allFinite() || !out.tau_earth.allFinite()) {
    return fault_output(kFaultNonFiniteOutput);  // weights not updated
  }

  if (!adaptation_enabled_) {  // anti-windup hold (ControlCore): τ from the current weights, no update
    out.w_norm = std::sqrt(w_sq_norm_);
    out.v_norm = std::sqrt(v_sq_norm_);
    return out;
  }

  // ---- Tuning laws, forward Euler, both at the previous weights ----
  const Scalar dt = params_.dt_s;
  const Scalar r_norm = std::sqrt(dotInOrder(r, r));
  const Scalar w_rate = dt * params_.f_gain;                    // dt·f
  const Scalar v_rate = dt * params_.g_gain;                    // dt·g
  const Scalar w_keep = 1.0 - w_rate * params_.kappa * r_norm;  // 1 − dt·κ·f·‖r‖ (e-modification)
  const Scalar v_keep = 1.0 - v_rate * params_.kappa * r_norm;  // 1 − dt·κ·g·‖r‖

  // Ŵr over all 61 rows, summed over the six outputs in index order (column by column of Ŵ).
  NnHiddenBarVector w_r;
  for (Eigen::Index i = 0; i < kNnHiddenBar; ++i) {
    w_r[i] = w(i, 0) * r[0];
  }
  for (Eigen::Index k = 1; k < kDof; ++k) {
    const Scalar rk = r[k];
    for (Eigen::Index i = 0; i < kNnHiddenBar; ++i) {
      w_r[i] += w(i, k) * rk;
    }
  }
  // a = dt·f·(σ̄ − σ̂′z): bias entry dt·f·1 (σ̂′ has a zero row there), hidden entries σ − σ′z.
  // b = dt·g·σ̂′ᵀŴr = dt·g·σ′ ⊙ (Ŵ rows 1..60)·r — the bias row of Ŵ does not feed back into V̂.
  NnHiddenBarVector a;
  NnHiddenVector b;
  a[0] = w_rate;
  for (Eigen::Index h = 0; h < kNnHidden; ++h) {
    const Scalar s = sigma_bar[h + 1];
    const Scalar s_prime = s * (1.0 - s);
    a[h + 1] = w_rate * (s - s_prime * z[h]);
    b[h] = v_rate * (s_prime * w_r[h + 1]);
  }

  // The norms of the updated weights without a pass over them (docs/nn-controller.md §13):
  //   ‖kŴ + a rᵀ‖² = k²‖Ŵ‖² + 2k·aᵀ(Ŵr) + ‖a‖²‖r‖²,   ‖kV̂ + x̄ bᵀ‖² = k²‖V̂‖² + 2k·bᵀz + ‖x̄‖²‖b‖²
  // (z = V̂ᵀx̄ and Ŵr are already here). Exact in real arithmetic; in floating point each step adds a few
  // ulp of relative error to the cached value, never fed back into the weights themselves.
  // They are also the guard, before anything is written: when every term is finite, every updated weight
  // is finite (|k·v| ≤ √(k²‖V̂‖²) and |x̄ᵢbⱼ| ≤ √(‖x̄‖²‖b‖²), both below 1.4e154), so a non-finite sum is the
  // only way the update could overflow, and then it is not made.
  // Written so that a zero factor gives a zero term even when its partner alone would overflow (k·‖Ŵ‖, not
  // k²‖Ŵ‖²; Σ(aᵢ‖r‖)², not ‖a‖²‖r‖²): a huge gain with r = 0 or Ŵ = 0 updates to finite weights, as the
  // element-wise update itself does. ‖x̄‖ ≥ 1 (the bias input), so ‖x̄‖²‖b‖² overflows only when x̄bᵀ does.
  const Scalar w_keep_norm = w_keep * std::sqrt(w_sq_norm_);
  const Scalar v_keep_norm = v_keep * std::sqrt(v_sq_norm_);
  Scalar a_r_sq = 0.0;
  for (Eigen::Index i = 0; i < kNnHiddenBar; ++i) {
    const Scalar ai_r = a[i] * r_norm;
    a_r_sq += ai_r * ai_r;
  }
  const Scalar w_sq_sum = w_keep_norm * w_keep_norm + 2.0 * (w_keep * dotInOrder(a, w_r)) + a_r_sq;
  const Scalar v_sq_sum = v_keep_norm * v_keep_norm + 2.0 * (v_keep * dotInOrder(b, z)) +
                          dotInOrder(x_bar, x_bar) * dotInOrder(b, b);
  if (!std::isfinite(w_sq_sum + v_sq_sum)) {     // before any clamp: std::max would turn a NaN into 0
    return fault_output(kFaultNonFiniteOutput);  // no update: the last finite weights stay
  }
  // A norm is ≥ 0; the sum of the three terms can round below 0 only when the weights are ≈ 0.
  const Scalar w_sq = std::max(0.0, w_sq_sum);
  const Scalar v_sq = std::max(0.0, v_sq_sum);
  // In place, element-wise (the same values as keep·Ŵ + a rᵀ and keep·V̂ + x̄ bᵀ evaluated whole).
  for (Eigen::Index k = 0; k < kDof; ++k) {
    const Scalar rk = r[k];
    for (Eigen::Index i = 0; i < kNnHiddenBar; ++i) {
      w(i, k) = w_keep * w(i, k) + a[i] * rk;
    }
  }
  for (Eigen::Index i = 0; i < kNnInputsBar; ++i) {
    const Scalar xi = x_bar[i];
    // Unrolled: the loop's own counting was a third of this loop's instructions (60 = 6 × 10).
#pragma GCC unroll 10
    for (Eigen::Index h = 0; h < kNnHidden; ++h) {
      v(i, h) = v_keep * v(i, h) + xi * b[h];
    }
  }
  w_sq_norm_ = w_sq;
  v_sq_norm_ = v_sq;

  // ---- Optional projection onto ‖Ẑ‖_F ≤ weight_norm_limit ----
  if (params_.weight_norm_limit > 0.0) {
    const Scalar z_norm_next = std::sqrt(w_sq_norm_ + v_sq_norm_);
    if (z_norm_next > params_.weight_norm_limit) {
      const Scalar shrink = params_.weight_norm_limit / z_norm_next;
      w *= shrink;
      v *= shrink;
      w_sq_norm_ *= shrink * shrink;
      v_sq_norm_ *= shrink * shrink;
      out.faults |= kFaultWeightNorm;
    }
  }
  out.w_norm = std::sqrt(w_sq_norm_);
  out.v_norm = std::sqrt(v_sq_norm_);
  return out;
}

}  // namespace auv::core
