// ControlLaw.hpp — what the controller node calls once per navigation sample: measurement in, commands and
// telemetry out (core::CoreOutput). Every law is the control core's one pipeline (NN, PD, or computed torque
// with a plant model the simulator supplies through core::CtModel), so every controller is fed and read
// through the same CAN path.
#pragma once

#include <cstdint>

#include "core/ControlCore.hpp"

namespace auv::app {

class ControlLaw {
 public:
  ControlLaw() = default;
  ControlLaw(const ControlLaw&) = delete;
  ControlLaw& operator=(const ControlLaw&) = delete;
  virtual ~ControlLaw() = default;

  /// One control period. Must be bounded, allocation-free and never return non-finite commands.
  [[nodiscard]] virtual const core::CoreOutput& step(const core::Measurement& measurement,
                                                     std::uint64_t tick) = 0;

  /// Start afresh at pose `eta` [m, rad] (called by the controller node when it arms): the reference rests
  /// at eta and any adaptive state returns to its configured initial value. Allocation-free. False if the
  /// law cannot run (it then stays unusable and the node faults).
  [[nodiscard]] virtual bool reset(const core::Vector6& eta) = 0;

  /// Thrusters the ESCs report as faulted (bit i = slot i): they get no thrust and the others carry the
  /// wrench; a cleared bit returns the thruster. Kept across reset(). Allocation-free. Default: ignored (a
  /// law without an allocator of its own).
  virtual void setFaultedThrusters(std::uint8_t mask) { static_cast<void>(mask); }
};

/// The control core as configured: ControllerMode kNn or kPd in the firmware; the simulator also runs
/// kComputedTorque, with its exact plant as the core::CtModel.
class CoreControlLaw final : public ControlLaw {
 public:
  /// False if the core rejects the configuration (unusable thruster layout, or kComputedTorque without a
  /// model). ct_model must outlive the law; the firmware passes none.
  [[nodiscard]] bool init(const core::CoreParams& params, const core::Vector6& initial_eta,
                          const core::CtModel* ct_model = nullptr) {
    params_ = params;
    ct_model_ = ct_model;
    return core_.init(params_, initial_eta, ct_model_);
  }
  /// Re-initialises the core (reference at eta, weights from the configured seed), keeping the faulted
  /// thrusters out. Fixed-size: no heap.
  [[nodiscard]] bool reset(const core::Vector6& eta) override {
    const bool ok = core_.init(params_, eta, ct_model_);
    core_.setDisabledThrusters(faulted_);
    return ok;
  }
  void setFaultedThrusters(std::uint8_t mask) override {
    faulted_ = mask;
    core_.setDisabledThrusters(faulted_);
  }
  [[nodiscard]] const core::CoreOutput& step(const core::Measurement& measurement,
                                             std::uint64_t tick) override {
    return core_.step(measurement, tick);
  }
  [[nodiscard]] core::ControlCore& core() { return core_; }
  [[nodiscard]] const core::ControlCore& core() const { return core_; }

 private:
  core::CoreParams params_{};
  core::ControlCore core_{};
  const core::CtModel* ct_model_ = nullptr;
  std::uint8_t faulted_ = 0U;
};

}  // namespace auv::app
