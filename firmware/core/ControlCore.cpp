// ControlCore.cpp — see ControlCore.hpp.
#include "core/ControlCore.hpp"

namespace auv::core {

bool ControlCore::init(const CoreParams& params, const Vector6& initial_eta, const CtModel* ct_model) {
  params_ = params;
  reference_.init(params.reference, initial_eta);
  controller_.init(params.controller);
  filter_.init(params.controller.filter_eta_cutoff_rad_s, params.controller.filter_nu_cutoff_rad_s,
               params.controller.dt_s);
  ct_.init(params.controller.lambda, ct_model);
  output_ = CoreOutput{};
  adaptation_hold_ = false;
  const bool law_ok = params.controller.mode != ControllerMode::kComputedTorque || ct_.hasModel();
  const bool allocator_ok = allocator_.init(params.thrusters, params.allocation);
  return law_ok && allocator_ok;
}

const CoreOutput& ControlCore::step(const Measurement& raw, std::uint64_t tick) {
  const Measurement& measurement = filter_.apply(raw);
  const bool computed_torque = params_.controller.mode == ControllerMode::kComputedTorque;
  // Reference → law.
  output_.tick = tick;
  output_.reference = reference_.step();
  if (computed_torque) {
    output_.control = ct_.step(output_.reference, measurement);
  } else {
    controller_.setAdaptationEnabled(!adaptation_hold_);
    output_.control = controller_.step(output_.reference, measurement);
  }

  // → allocation, or the safe state.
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
  if (computed_torque) {
    adaptation_hold_ = false;  // nothing adapts
    output_.adaptation_held = false;
    return output_;
  }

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
