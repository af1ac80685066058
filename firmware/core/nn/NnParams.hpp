// NnParams.hpp — sizes and configuration of the two-layer NN controller (docs/nn-controller.md;
// Kuljača et al. §4-5; Lewis, Yesildirek & Liu 1996). Defaults are the paper's §5 values; where the paper is
// silent (Kz, Z_B, input scaling, weight initialisation) the default is ours and the reason is written next
// to it.
#pragma once

#include <cstdint>

#include "core/Types.hpp"

namespace auv::core {

inline constexpr int kNnInputs = 5 * kDof;  //!< x = [η̇dᵀ η̈dᵀ ηdᵀ η̇ᵀ ηᵀ]ᵀ, paper eq. (30)
inline constexpr int kNnHidden = 60;        //!< N_h, paper §5 ("N_w = 60")
inline constexpr int kNnInputsBar = kNnInputs + 1;  //!< x̄ = [1; x], bias first
inline constexpr int kNnHiddenBar = kNnHidden + 1;  //!< σ̄ = [1; σ], bias first

/// Offsets of the five blocks of x (each kDof long), paper eq. (30).
inline constexpr int kNnBlockEtaDDot = 0 * kDof;   //!< η̇d  [m/s, rad/s]
inline constexpr int kNnBlockEtaDDdot = 1 * kDof;  //!< η̈d  [m/s², rad/s²]
inline constexpr int kNnBlockEtaD = 2 * kDof;      //!< ηd   [m, rad]
inline constexpr int kNnBlockEtaDot = 3 * kDof;    //!< η̇ = J(η)ν [m/s, rad/s]
inline constexpr int kNnBlockEta = 4 * kDof;       //!< η    [m, rad]

using NnInputVector = Eigen::Matrix<Scalar, kNnInputs, 1>;
using NnInputBarVector = Eigen::Matrix<Scalar, kNnInputsBar, 1>;  //!< x̄ = [1; x]
using NnHiddenVector = Eigen::Matrix<Scalar, kNnHidden, 1>;
using NnHiddenBarVector = Eigen::Matrix<Scalar, kNnHiddenBar, 1>;  //!< σ̄ = [1; σ]
/// V̂ 31×60, stored row by row: the 60 weights of one input are adjacent, so z = V̂ᵀx̄ and the V̂ update run
/// along contiguous rows (NnController.cpp). The storage order changes no value and no index: v(i, j) is
/// input i, hidden unit j.
using NnVMatrix = Eigen::Matrix<Scalar, kNnInputs + 1, kNnHidden, Eigen::RowMajor>;
using NnWMatrix = Eigen::Matrix<Scalar, kNnHidden + 1, kDof>;  //!< Ŵ 61×6

enum class ControllerMode : std::uint8_t {
  kNn,  //!< PD + NN feed-forward + robustifying term, weights adapted online
  kPd,  //!< NN off: τ_η = Kv r only (same Kv, Λ) — the baseline
  /// Computed torque with a vehicle model (ComputedTorqueLaw, same Λ): the simulator's perfect-knowledge
  /// baseline. Needs a CtModel passed to ControlCore::init; the firmware has none and never selects it.
  kComputedTorque,
};

/// Default input scaling (ours, not the paper's). The paper feeds raw x; we scale every element so each
/// block is O(1) for the NPS AUV II: positions are tens of metres → 0.1 /m (30 m → 3); angles stay below
/// ~0.5 rad (yaw below π) → 1 /rad; speeds ~1 m/s, rates ~0.1 rad/s, accelerations ≤ ~0.5 m/s² → 1 s/m,
/// 1 s²/m. Reason: z = V̂ᵀx̄ sums 31 terms; with raw positions (|x| ≈ 50 m in six entries) and V̂ ≈ ±0.5,
/// |z| reaches tens, σ saturates, σ′ = σ(1−σ) → 0 and both the σ′ correction in Ŵ̇ and the whole V̂̇ law
/// stop (the hidden layer no longer learns); V̂̇ ∝ x̄ also makes large inputs drive V̂ hardest. O(1).
[[nodiscard]] inline NnInputVector defaultNnInputScale() {
  constexpr Scalar kPositionScale = 0.1;  //!< [1/m]: tens of metres → O(1)
  constexpr Scalar kUnitScale = 1.0;      //!< [s/m, 1/rad, …]: already O(1)
  NnInputVector s = NnInputVector::Constant(kUnitScale);
  s.segment<3>(kNnBlockEtaD).setConstant(kPositionScale);  // x, y, z of ηd; angles keep kUnitScale
  s.segment<3>(kNnBlockEta).setConstant(kPositionScale);   // x, y, z of η
  return s;
}

struct NnControllerParams {
  ControllerMode mode = ControllerMode::kNn;
  Vector6 kv = Vector6::Constant(220.0);    //!< diag(Kv), paper §5 [N s/m, N m s/rad]
  Vector6 lambda = Vector6::Constant(5.0);  //!< diag(Λ), paper §5 [1/s]
  Scalar f_gain = 545.0;                    //!< F = f·I (61×61), paper §5
  Scalar g_gain = 73.0;                     //!< G = g·I (31×31), paper §5
  Scalar kappa = 0.0005;                    //!< e-modification gain κ, paper §5 ("k")

  /// Robustifying gain Kz [N s/m per unit ‖Ẑ‖_F] — not in the paper (ours). The proof (eqs. 23-26) only
  /// needs Kz > C₂, the unknown constant bounding the Taylor remainder; it cannot be computed, so the value
  /// is chosen by scale. Public Lewis-lab code uses 0.01–1 (Cremer's nn_controller.cpp 0.05) on arms with
  /// forces of a few newtons. The term acts as extra derivative gain Kz(‖Ẑ‖_F + Z_B) on r and must stay a
  /// small fraction of Kv = 220, but ‖Ŵ‖ scales with the force the net must supply: with σ̄ ≈ 0.5, ‖σ̄‖ ≈ 4,
  /// so a 2 kN feed-forward (5.4 t NPS AUV) needs ‖Ŵ‖ ≳ 500, and transients push it further (≈ 2000 on the
  /// 100 kg test plant of NnControllerLearningTest). Hence the low end, 0.01: 0.01·(‖Ẑ‖(0) ≈ 12 + 100) ≈ 1.1
  /// (0.5 % of Kv) at start, 21 (10 %) at ‖Ẑ‖_F = 2000; it would reach Kv/4 only at ‖Ẑ‖_F ≈ 5400.
  Scalar kz = 0.01;
  /// Z_B, the assumed bound ‖Z‖_F < Z_B on the ideal weights (paper eq. 14) — not in the paper; 100 as in
  /// the public implementations (matlab-ice, nn_controller.cpp). For a vehicle of this size the ideal
  /// weights are probably larger, but Z_B enters the control only through the constant part Kz·Z_B = 1 N s/m
  /// of the robust gain (and the proof's residual set), so its exact value hardly matters; it is config.
  Scalar z_bound = 100.0;

  NnInputVector input_scale = defaultNnInputScale();  //!< x_i ← input_scale_i · x_i before the net [1/unit]

  /// V̂(0) uniform in ±init_v_range, seeded (ours). Zero Ŵ and zero V̂ together keep all hidden units
  /// identical forever (their gradients are identical), so V̂ is randomised. 0.5 (not Lewis's ±0.01): the
  /// bias row alone then spreads the units over σ ∈ (0.38, 0.62), so they differ from the first step, while
  /// for O(1) scaled inputs std(z) ≈ 0.5·√(31/3) ≈ 1.6, well inside the non-saturated range |z| < 4.
  Scalar init_v_range = 0.5;
  /// Ŵ(0) uniform in ±init_w_range, seeded. Default 0: f̂ = Ŵᵀσ̄ = 0 at the first step, so switching the
  /// controller on is bumpless (it starts as PD + robust term) and the output layer learns from there.
  Scalar init_w_range = 0.0;
  std::uint64_t seed = 1U;  //!< PRNG (SplitMix64) seed for the weight initialisation
  /// ‖Ẑ‖_F projection radius; 0 = off (default: the e-modification already bounds the weights, paper §4).
  Scalar weight_norm_limit = 0.0;
  Scalar dt_s = 0.001;  //!< forward-Euler step of the tuning laws [s] (1 kHz loop)
  /// Per-DOF inertia scale S [kg, kg, kg, kg m², kg m², kg m²]: τ_η = S·(f̂ + Kv r + Kz(‖Ẑ‖_F + Z_B) r).
  /// Default 1 = the paper's equations literally. Why it exists: the paper's gains (Kv = 220, F = 545,
  /// G = 73) are not dimensionless, and on the dimensional NPS AUV II (M_11 ≈ 6023 kg) they give a PD loop
  /// with a 27 s time constant and an adaptation loop that needs output weights of O(10³) — where the V̂ law,
  /// whose gain grows with ‖Ŵ‖², goes unstable (measured: auv_offline, see config/scenarios/README.md).
  /// With S = diag(M_ii) the controller acts on the mass-normalised plant S⁻¹M ≈ I, the regime of Lewis's
  /// unit-inertia robot examples that the paper's numbers fit: Kv is then a rate [1/s] and the NN learns
  /// S⁻¹f, an acceleration of O(0.1–1). The tuning laws are unchanged (they act on r); the closed-loop
  /// analysis of paper §4 holds for the normalised plant when S is a scalar multiple of I and, to first
  /// order in the off-diagonal inertia, for diagonal S. Every entry must be > 0.
  Vector6 inertia_scale = Vector6::Ones();
  /// Anti-windup against actuator limits (ours; not in the paper): when the wrench the thrusters achieved on
  /// the previous tick falls short of the requested one by more than this fraction, ‖τ_ach − τ‖/‖τ‖, the
  /// next tick does not adapt the weights (τ is still computed). The tuning laws assume the plant receives τ;
  /// under saturation the error they integrate is the actuator's, and the weights wind up (measured on the
  /// NPS AUV with current and navigation noise, config/scenarios/RESULTS.md). 0 = off (the paper literally).
  Scalar adaptation_hold_shortfall = 0.0;
  /// Measurement low-pass before the law (ours; not in the paper; core/MeasurementFilter.hpp): cutoff ω_f
  /// per state of η [rad/s], 0 = off (the default: the law sees the navigation solution as it is).
  Vector6 filter_eta_cutoff_rad_s = Vector6::Zero();
  /// The same for ν [rad/s], 0 = off.
  Vector6 filter_nu_cutoff_rad_s = Vector6::Zero();
};

}  // namespace auv::core
