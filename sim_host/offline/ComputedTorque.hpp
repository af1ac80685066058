// ComputedTorque.hpp — the simulator's side of the computed-torque baseline (docs/nn-controller.md §8): the
// EXACT plant model (mass matrix, every hull term, the true current) as the core's CtModel. The law itself
// and its pipeline (reference → law → allocation → safe state) are the control core's
// (core/ct/ComputedTorqueLaw.hpp, core/ControlCore.hpp, ControllerMode::kComputedTorque); the simulator only
// passes this model to ControlCore::init (through app::CoreControlLaw). Never part of the firmware.
#pragma once

#include "core/Types.hpp"
#include "core/ct/CtModel.hpp"
#include "sim_host/offline/PlantModel.hpp"

namespace auv::sim {

class PlantCtModel final : public core::CtModel {
 public:
  /// `current` is the simulator's current sample (updated by SimNode::publish); both must outlive this.
  PlantCtModel(const PlantModel& plant, const CurrentSample& current) : plant_(&plant), current_(&current) {}

  /// The plant's M [kg, kg m, kg m²].
  [[nodiscard]] const Matrix6& massMatrix() const override { return plant_->massMatrix(); }
  /// The plant's ν̇(η, ν, τ = 0, current) [m/s², rad/s²]. O(1).
  [[nodiscard]] Vector6 unforcedAcceleration(const Vector6& eta, const Vector6& nu) const override;

 private:
  const PlantModel* plant_;
  const CurrentSample* current_;
};

}  // namespace auv::sim
