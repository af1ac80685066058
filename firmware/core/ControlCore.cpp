// ControlCore.cpp — see ControlCore.hpp.
#include "core/ControlCore.hpp"

namespace auv::core {

bool ControlCore::init(const CoreParams& params, const Vector6& initial_eta) {
  params_ = params;
  reference_.init(params.reference, initial_eta);
  controller_.init(params.controller);
  output_ = CoreOutput{};
  adaptation_hold_ = false;
  return allocator_.init(params.thrusters, params.allocation);
}

const CoreOutput& ControlCore::step(const Measurement& measurement, std::uint64_t tick) {
  output_.tick = tick;
  output_.reference = reference_.step();
  controller_.setAdaptationEnabled(!adaptation_hold_);
  output_.control = controller_.step(output_.reference, measurement);

  constexpr std::uint32_t kForceZero = kFaultNonFiniteInput | kFaultNonFiniteOutput;
  if ((output_.control.faults & kForceZero) != 0U) {
    output_.allocation = AllocationResult{};  // zero thrust, zero command
    allocator_.reset();                       // the rate limit restarts from rest
    output_.safe_state = true;
  } else {
    output_.allocation = allocator_.allocate(output_.control.tau_body);
    output_.safe_state = false;
  }
  output_.faults = output_.control.faults | output_.allocation.faults;

  // Anti-windup (NnParams::adaptation_hold_shortfall): hold the weights next tick if the thrusters fell
  // short.
  const Scalar hold = params_.controller.adaptation_hold_shortfall;
  adaptation_hold_ = false;
  if (hold > 0.0) {
    const Scalar requested = output_.control.tau_body.norm();
    adaptation_hold_ =
        requested > 0.0 && (output_.allocation.achieved - output_.control.tau_body).norm() > hold * requested;
  }
  output_.adaptation_held = !controller_.adaptationEnabled();
  return output_;
}

}  // namespace auv::core
