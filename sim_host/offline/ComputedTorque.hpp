// ComputedTorque.hpp — the simulator-only baseline (docs/nn-controller.md §8): computed-torque control with
// the EXACT plant model (mass matrix, every hull term, the true current). It shows the best any controller
// could do with perfect knowledge, to put the NN's and the PD's errors in scale. Never part of the firmware.
//
// Law (earth-fixed error e = ηd − η, roll/yaw wrapped; ė = η̇d − J(η)ν):
//   η̈_cmd = η̈d + 2Λė + Λ²e                      (critically damped error dynamics, poles at −Λ)
//   ν̇_des = J(η)⁻¹ (η̈_cmd − J̇(η, η̇)ν)
//   τ     = M (ν̇_des − ν̇(η, ν, τ = 0, current))  (ν̇ is affine in τ with slope M⁻¹)
// J̇ν is taken by a one-sided difference of J along η̇ over h = 1e-7 s (J is smooth away from θ = ±90°;
// the error is O(h) ≈ 1e-7 relative, far below the sensor noise).
#pragma once

#include "core/Measurement.hpp"
#include "core/Types.hpp"
#include "core/reference/ReferenceSample.hpp"
#include "sim_host/offline/PlantModel.hpp"

namespace auv::sim {

class ComputedTorque {
 public:
  /// lambda: diag(Λ) [1/s] (the NN's Λ, so both shape the error alike). The model must outlive this.
  ComputedTorque(const PlantModel& model, const Vector6& lambda) : model_(&model), lambda_(lambda) {}

  void setLambda(const Vector6& lambda) { lambda_ = lambda; }

  /// Body wrench τ [N, N m] for this reference, measurement and the true current. O(1).
  [[nodiscard]] Vector6 wrench(const core::ReferenceSample& ref, const core::Measurement& meas,
                               const CurrentSample& current) const;

 private:
  const PlantModel* model_;
  Vector6 lambda_;
};

}  // namespace auv::sim
