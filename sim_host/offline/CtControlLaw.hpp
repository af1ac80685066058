// CtControlLaw.hpp — the computed-torque baseline behind the firmware's ControlLaw interface: the same
// reference generator and the same thruster allocation as the core, with ComputedTorque in place of the NN
// controller. Simulator only (it reads the true current and the exact model).
#pragma once

#include "app/ControlLaw.hpp"
#include "core/allocation/ControlAllocator.hpp"
#include "core/reference/ReferenceGenerator.hpp"
#include "sim_host/offline/ComputedTorque.hpp"

namespace auv::sim {

class CtControlLaw final : public app::ControlLaw {
 public:
  /// `current` is the simulator's current sample (updated by SimNode::publish); both must outlive this.
  CtControlLaw(const PlantModel& model, const CurrentSample& current)
      : ct_(model, core::Vector6::Zero()), current_(&current) {}

  [[nodiscard]] bool init(const core::CoreParams& params, const core::Vector6& initial_eta);
  /// Start afresh (the node arms): the reference rests at eta, the allocator's rate-limit memory is cleared.
  [[nodiscard]] bool reset(const core::Vector6& eta) override;
  [[nodiscard]] const core::CoreOutput& step(const core::Measurement& measurement,
                                             std::uint64_t tick) override;
  /// The same reallocation as the firmware's core on an ESC fault (kept across reset()).
  void setFaultedThrusters(std::uint8_t mask) override;

 private:
  ComputedTorque ct_;
  const CurrentSample* current_;
  core::CoreParams params_{};
  core::ReferenceGenerator reference_{};
  core::ControlAllocator allocator_{};
  core::CoreOutput out_{};
  std::uint8_t faulted_ = 0U;
};

}  // namespace auv::sim
