// NnController.hpp — the paper's adaptive two-layer NN trajectory-tracking controller (Kuljača,
// Gadewadikar & Horvat §4, with the printed typos corrected as in
// docs/nn-controller.md §7; tuning laws of Lewis, Yesildirek & Liu, IEEE TNN 7(2), 1996).
//
// One step, all earth-fixed unless noted (sizes: x̄ 31, σ̄ 61, V̂ 31×60, Ŵ 61×6, bias first):
//   e  = ηd − η            (roll e₃ and yaw e₅ wrapped to (−π, π]; x, y, z and pitch are not)
//   ė  = η̇d − J(η)ν,  r = ė + Λe
//   x  = input_scale ⊙ [η̇d; η̈d; ηd; η̇; η]   (paper eq. 30),  x̄ = [1; x]
//   z  = V̂ᵀx̄,  σ = 1/(1+e^(−z)),  σ̄ = [1; σ],  f̂ = Ŵᵀσ̄
//   τ_η = f̂ + Kv r + Kz(‖Ẑ‖_F + Z_B) r,  ‖Ẑ‖_F² = ‖Ŵ‖_F² + ‖V̂‖_F²       (paper eqs. 15-16)
//   τ  = J(η)ᵀ τ_η                                                         (body frame)
// τ uses the weights of the previous step. Then one forward-Euler step of the tuning laws, both evaluated
// at the previous weights (so the V̂ law sees the OLD Ŵ):
//   Ŵ ← Ŵ + dt·(F σ̄ rᵀ − F σ̂′ z rᵀ − κ F ‖r‖ Ŵ)
//   V̂ ← V̂ + dt·(G x̄ (σ̂′ᵀ Ŵ r)ᵀ − κ G ‖r‖ V̂)
// with F = f·I, G = g·I and σ̂′ = [0-row; diag(σ(1−σ))] (61×60). σ̂′ is never formed: σ̂′z is
// [0; σ′⊙z] and σ̂′ᵀŴr is σ′ ⊙ (rows 1..60 of Ŵ)·r. The bias row of Ŵ thus gets F·1·rᵀ and no σ′ term.
// (A printed "F σ̂ rᵀ" means σ̄, the only conformable reading with Ŵ 61×6; docs/nn-controller.md §5.)
//
// PD mode: τ_η = Kv r, weights untouched, f̂ = 0.
// Guards (never a NaN out): non-finite reference or measurement → kFaultNonFiniteInput; a non-finite τ, or
// an update whose weights would not all be finite (detected before anything is written, through the
// predicted ‖Ŵ⁺‖²+‖V̂⁺‖², which is non-finite iff some updated weight would be non-finite or so large
// (> ~1e154) that the norm overflows) → kFaultNonFiniteOutput, weights left at the last finite values. On
// either fault every vector of the output is zero; w_norm and v_norm still report the (held) weights.
// Optional projection: if weight_norm_limit > 0 and ‖Ẑ‖_F exceeds it after the update, Ŵ and V̂ are scaled
// by the same factor onto the ball and kFaultWeightNorm (informational, output still valid) is set.
//
// Arithmetic (docs/nn-controller.md §13). One copy of the weights (Ŵ 61×6 column-major, V̂ 31×60 row-major:
// 17.8 KB), updated in place once the guard has passed. Every sum runs in a fixed index order written out in
// NnController.cpp (not Eigen's), with no fused multiply-add (-ffp-contract=off) and the logistic from the
// core's own exp (PortableExp.hpp), so the step gives the same bits on every target; the element-wise inner
// loops vectorise where the target has SIMD. The updated norms come from
//   ‖kŴ + a rᵀ‖² = k²‖Ŵ‖² + 2k·aᵀ(Ŵr) + ‖a‖²‖r‖²,  ‖kV̂ + x̄ bᵀ‖² = k²‖V̂‖² + 2k·bᵀz + ‖x̄‖²‖b‖²
// with z = V̂ᵀx̄ and Ŵr already at hand, instead of two passes over the weights; the cached norms then carry a
// relative error that grows by at most a few ulp per step (NnNormIdentityTest), which only the robust term
// and the projection see. No heap, no exceptions, fixed loop bounds. reset() regenerates the seeded weights
// from the PRNG. Floating-point operations per NN-mode step (n̄ = 31, N_h = 60, N̄_h = 61, m = 6; a
// multiply-add = 2; itemised in tests/bench/CoreBench.cpp):
//   forward  z = V̂ᵀx̄ 3 660, σ (own exp) 2 220, f̂ = Ŵᵀσ̄ 726, J(η), errors, τ ~255   ≈ 6 860 + 6 sin/cos
//   update   V̂ 5 580, Ŵ 1 098, Ŵr 671, a, b 420, the norms 616, ‖r‖ and factors 19   ≈ 8 400 + 4 sqrt
//   total    ≈ 15 300 flops per step. PD mode ≈ 250 flops + 6 sin/cos.
#pragma once

#include <cstdint>

#include "core/Measurement.hpp"
#include "core/Types.hpp"
#include "core/nn/ControllerOutput.hpp"
#include "core/nn/NnParams.hpp"
#include "core/reference/ReferenceSample.hpp"

namespace auv::core {

class NnController {
 public:
  /// Initialised with the default (paper) parameters. O(N_h·n̄), no heap.
  NnController();

  /// Store params and seed the weights: V̂ (column-major, element (0,0) first) then Ŵ, each uniform in
  /// ±init_v_range / ±init_w_range from SplitMix64(seed). Params are taken as given (the configuration
  /// loader validates them; see paramsValid()). O(N_h·n̄ + N̄_h·m), no heap.
  void init(const NnControllerParams& params);

  /// One control step (see the file comment). Time: O(N_h·(n̄ + m)) — about 15 kflop, constant.
  [[nodiscard]] ControllerOutput step(const ReferenceSample& ref, const Measurement& meas);

  /// Weights back to the seeded initial values of the current params. O(N_h·n̄ + N̄_h·m).
  /// Anti-windup hold: while false, step() computes τ from the current weights but does not adapt them.
  /// ControlCore clears it on a tick after the thrusters could not deliver the requested wrench. O(1).
  void setAdaptationEnabled(bool enabled) { adaptation_enabled_ = enabled; }
  [[nodiscard]] bool adaptationEnabled() const { return adaptation_enabled_; }

  void reset();

  [[nodiscard]] const NnWMatrix& w() const;  //!< current Ŵ (61×6). O(1).
  [[nodiscard]] const NnVMatrix& v() const;  //!< current V̂ (31×60). O(1).

  /// Replace the weights (tests, warm start). Non-finite weights are rejected: the weights stay as they
  /// were (the caller can compare w()/v()). No projection is applied here. O(N_h·n̄ + N̄_h·m).
  void setWeights(const NnWMatrix& w, const NnVMatrix& v);

  [[nodiscard]] const NnControllerParams& params() const;  //!< O(1)

  /// True when every parameter is finite, gains, ranges and limits are ≥ 0 and dt_s > 0. O(n).
  [[nodiscard]] static bool paramsValid(const NnControllerParams& params);

 private:
  bool adaptation_enabled_ = true;
  /// Recompute the cached squared norms of the current weights. O(N_h·n̄).
  void refreshNorms();

  NnControllerParams params_{};
  NnWMatrix w_ = NnWMatrix::Zero();  //!< Ŵ, updated in place
  NnVMatrix v_ = NnVMatrix::Zero();  //!< V̂, updated in place
  Scalar w_sq_norm_ = 0.0;           //!< ‖Ŵ‖_F² of the current weights
  Scalar v_sq_norm_ = 0.0;           //!< ‖V̂‖_F² of the current weights
};

}  // namespace auv::core
