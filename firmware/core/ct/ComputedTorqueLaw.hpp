// ComputedTorqueLaw.hpp — computed-torque trajectory tracking with a vehicle model (CtModel): the baseline
// that shows the best any controller could do with perfect knowledge, to put the NN's and the PD's errors
// in scale (docs/nn-controller.md §8). The simulator supplies its exact plant; the firmware has no model and
// never selects this law.
//
// Law (earth-fixed error e = trackingError(ηd, η), Kinematics.hpp; ė = η̇d − J(η)ν):
//   η̈_cmd = η̈d + 2Λė + Λ²e                      (critically damped error dynamics, poles at −Λ)
//   ν̇_des = J(η)⁻¹ (η̈_cmd − J̇(η, η̇)ν)
//   τ     = M (ν̇_des − ν̇(η, ν, τ = 0))           (ν̇ is affine in τ with slope M⁻¹)
// J̇ν is taken by a one-sided difference of J along η̇ over h = 1e-7 s (J is smooth away from θ = ±90°; the
// error is O(h) ≈ 1e-7 relative, far below the sensor noise). J⁻¹ and J⁻ᵀ by partial-pivot LU of the fixed
// 6×6 (no heap). Guards (never a NaN out): non-finite reference or measurement → kFaultNonFiniteInput, a
// non-finite τ → kFaultNonFiniteOutput; both with every vector of the output zero, which ControlCore turns
// into exact zero commands. No loops beyond fixed 6×6 products and one 6×6 LU per J solve.
#pragma once

#include "core/Measurement.hpp"
#include "core/Types.hpp"
#include "core/ct/CtModel.hpp"
#include "core/nn/ControllerOutput.hpp"
#include "core/reference/ReferenceSample.hpp"

namespace auv::core {

class ComputedTorqueLaw {
 public:
  /// lambda: diag(Λ) [1/s] (the NN's Λ, so both shape the error alike). The model must outlive the law;
  /// nullptr leaves the law unusable (step() faults).
  void init(const Vector6& lambda, const CtModel* model) {
    lambda_ = lambda;
    model_ = model;
  }
  [[nodiscard]] bool hasModel() const { return model_ != nullptr; }

  /// τ in both frames and the error e (other fields zero: no NN, no filtered error). O(1).
  [[nodiscard]] ControllerOutput step(const ReferenceSample& ref, const Measurement& meas) const;

 private:
  Vector6 lambda_ = Vector6::Zero();
  const CtModel* model_ = nullptr;
};

}  // namespace auv::core
