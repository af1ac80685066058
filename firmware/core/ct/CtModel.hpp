// CtModel.hpp — what the computed-torque law needs to know about the vehicle, as a small interface the
// simulator implements with its exact plant (sim_host/offline/ComputedTorque.hpp). The firmware never
// implements it: a ControlCore configured for NN or PD holds no model, and the bare-metal image links no
// plant. Both members are evaluated once per control step.
#pragma once

#include "core/Types.hpp"

namespace auv::core {

class CtModel {
 public:
  /// Mass matrix M = M_RB + M_A (rigid body plus added mass) [kg, kg m, kg m²]. The reference must stay
  /// valid for the model's lifetime.
  [[nodiscard]] virtual const Matrix6& massMatrix() const = 0;

  /// The body acceleration ν̇ [m/s², rad/s²] the vehicle has at pose η [m, rad] and body velocity ν
  /// [m/s, rad/s] under zero wrench: M⁻¹(−C(ν)ν − D(ν)ν − g(η)) plus whatever the model adds (an ocean
  /// current). ν̇ is affine in the wrench with slope M⁻¹, so τ = M(ν̇_des − this) gives ν̇ = ν̇_des. O(1).
  [[nodiscard]] virtual Vector6 unforcedAcceleration(const Vector6& eta, const Vector6& nu) const = 0;

 protected:
  // Never deleted through this interface: a protected non-virtual destructor keeps operator delete out of
  // the bare-metal image (a public virtual one would put it in every vtable).
  CtModel() = default;
  CtModel(const CtModel&) = default;
  CtModel& operator=(const CtModel&) = default;
  ~CtModel() = default;
};

}  // namespace auv::core
