// NnController.cpp — see NnController.hpp for the equations, guards and cost.
#include "core/nn/NnController.hpp"

#include <cmath>

#include "core/Kinematics.hpp"
#include "core/nn/SplitMix64.hpp"

namespace auv::core {
namespace {

/// Logistic sigmoid. Finite for every finite z: exp(−z) → +inf gives 1/inf = 0, never NaN.
[[nodiscard]] Scalar logistic(Scalar z) {
  return 1.0 / (1.0 + std::exp(-z));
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
  active_ = 0U;
  NnVMatrix& v = v_[active_];
  NnWMatrix& w = w_[active_];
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
  w_[1U - active_].setZero();
  v_[1U - active_].setZero();
  refreshNorms();
}

const NnWMatrix& NnController::w() const {
  return w_[active_];
}

const NnVMatrix& NnController::v() const {
  return v_[active_];
}

void NnController::setWeights(const NnWMatrix& w, const NnVMatrix& v) {
  if (!w.allFinite() || !v.allFinite()) {
    return;  // rejected: keep the current (finite) weights
  }
  w_[active_] = w;
  v_[active_] = v;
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
  w_sq_norm_ = w_[active_].squaredNorm();
  v_sq_norm_ = v_[active_].squaredNorm();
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
  const NnWMatrix& w = w_[active_];
  const NnVMatrix& v = v_[active_];
  NnInputBarVector x_bar;
  x_bar[0] = 1.0;  // bias input
  x_bar.segment<kDof>(1 + kNnBlockEtaDDot) = ref.eta_d_dot;
  x_bar.segment<kDof>(1 + kNnBlockEtaDDdot) = ref.eta_d_ddot;
  x_bar.segment<kDof>(1 + kNnBlockEtaD) = ref.eta_d;
  x_bar.segment<kDof>(1 + kNnBlockEtaDot) = eta_dot;
  x_bar.segment<kDof>(1 + kNnBlockEta) = meas.eta;
  x_bar.tail<kNnInputs>().array() *= params_.input_scale.array();

  NnHiddenVector z;
  z.noalias() = v.transpose() * x_bar;
  NnHiddenBarVector sigma_bar;
  sigma_bar[0] = 1.0;  // bias unit
  for (Eigen::Index h = 0; h < kNnHidden; ++h) {
    sigma_bar[h + 1] = logistic(z[h]);
  }
  Vector6 f_hat;
  f_hat.noalias() = w.transpose() * sigma_bar;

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

  // ---- Tuning laws, forward Euler, both at the previous weights, written out of place ----
  const Scalar dt = params_.dt_s;
  const Scalar r_norm = r.norm();
  const Scalar w_rate = dt * params_.f_gain;                    // dt·f
  const Scalar v_rate = dt * params_.g_gain;                    // dt·g
  const Scalar w_keep = 1.0 - w_rate * params_.kappa * r_norm;  // 1 − dt·κ·f·‖r‖ (e-modification)
  const Scalar v_keep = 1.0 - v_rate * params_.kappa * r_norm;  // 1 − dt·κ·g·‖r‖

  // a = dt·f·(σ̄ − σ̂′z): bias entry dt·f·1 (σ̂′ has a zero row there), hidden entries σ − σ′z.
  // b = dt·g·σ̂′ᵀŴr = dt·g·σ′ ⊙ (Ŵ rows 1..60)·r — the bias row of Ŵ does not feed back into V̂.
  NnHiddenVector w_hidden_r;
  w_hidden_r.noalias() = w.bottomRows<kNnHidden>() * r;
  NnHiddenBarVector a;
  NnHiddenVector b;
  a[0] = w_rate;
  for (Eigen::Index h = 0; h < kNnHidden; ++h) {
    const Scalar s = sigma_bar[h + 1];
    const Scalar s_prime = s * (1.0 - s);
    a[h + 1] = w_rate * (s - s_prime * z[h]);
    b[h] = v_rate * (s_prime * w_hidden_r[h]);
  }

  NnWMatrix& w_next = w_[1U - active_];
  NnVMatrix& v_next = v_[1U - active_];
  // Out-of-place rank-1 updates, then the norms: Eigen vectorises both (the element loops with a running
  // Σ value² were bound by that one dependent add chain: BM_NnControllerStep 2.0 → 1.7 µs CPU).
  w_next.noalias() = w_keep * w + a * r.transpose();
  v_next.noalias() = v_keep * v + x_bar * b.transpose();
  const Scalar w_sq = w_next.squaredNorm();
  const Scalar v_sq = v_next.squaredNorm();
  if (!std::isfinite(w_sq + v_sq)) {
    return fault_output(kFaultNonFiniteOutput);  // candidate discarded: the last finite weights stay
  }
  active_ = 1U - active_;
  w_sq_norm_ = w_sq;
  v_sq_norm_ = v_sq;

  // ---- Optional projection onto ‖Ẑ‖_F ≤ weight_norm_limit ----
  if (params_.weight_norm_limit > 0.0) {
    const Scalar z_norm_next = std::sqrt(w_sq_norm_ + v_sq_norm_);
    if (z_norm_next > params_.weight_norm_limit) {
      const Scalar shrink = params_.weight_norm_limit / z_norm_next;
      w_[active_] *= shrink;
      v_[active_] *= shrink;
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
