// CtControlLaw.cpp — see CtControlLaw.hpp.
#include "sim_host/offline/CtControlLaw.hpp"

#include <Eigen/LU>

#include "core/Kinematics.hpp"

namespace auv::sim {

bool CtControlLaw::init(const core::CoreParams& params, const core::Vector6& initial_eta) {
  params_ = params;
  ct_.setLambda(params_.controller.lambda);
  return reset(initial_eta);
}

bool CtControlLaw::reset(const core::Vector6& eta) {
  reference_.init(params_.reference, eta);
  out_ = core::CoreOutput{};
  const bool ok = allocator_.init(params_.thrusters, params_.allocation);
  setFaultedThrusters(faulted_);
  return ok;
}

void CtControlLaw::setFaultedThrusters(std::uint8_t mask) {
  faulted_ = mask;
  allocator_.setDisabledThrusters(faulted_);
}

const core::CoreOutput& CtControlLaw::step(const core::Measurement& measurement, std::uint64_t tick) {
  out_.tick = tick;
  out_.reference = reference_.step();
  core::ControllerOutput& c = out_.control;
  c = core::ControllerOutput{};
  c.tau_body = ct_.wrench(out_.reference, measurement, *current_);
  c.error = out_.reference.eta_d - measurement.eta;
  c.error[core::kRoll] = core::wrapAngle(c.error[core::kRoll]);
  c.error[core::kYaw] = core::wrapAngle(c.error[core::kYaw]);
  if (!c.tau_body.allFinite()) {
    c.tau_body.setZero();
    c.faults |= core::kFaultNonFiniteOutput;
  }
  c.tau_earth = core::jacobian(measurement.eta).transpose().partialPivLu().solve(c.tau_body);
  out_.allocation = allocator_.allocate(c.tau_body);
  out_.faults = c.faults | out_.allocation.faults;
  out_.safe_state = (c.faults & core::kFaultNonFiniteOutput) != 0U;
  return out_;
}

}  // namespace auv::sim
