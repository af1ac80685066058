// ControlLaw.hpp — what the controller node calls once per navigation sample: measurement in, commands and
// telemetry out (core::CoreOutput). The firmware's law is the control core (NN or PD); the simulator adds a
// computed-torque law with the exact plant model behind the same interface, so every controller is fed and
// read through the same CAN path.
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
  [[nodiscard]] virtual const core::CoreOutput& step(const core::Measurement& measurement, std::uint64_t tick) = 0;
};

/// The firmware's law: the control core as configured (ControllerMode kNn or kPd).
class CoreControlLaw final : public ControlLaw {
 public:
  /// False if the core rejects the configuration (unusable thruster layout).
  [[nodiscard]] bool init(const core::CoreParams& params, const core::Vector6& initial_eta) {
    return core_.init(params, initial_eta);
  }
  [[nodiscard]] const core::CoreOutput& step(const core::Measurement& measurement, std::uint64_t tick) override {
    return core_.step(measurement, tick);
  }
  [[nodiscard]] core::ControlCore& core() { return core_; }
  [[nodiscard]] const core::ControlCore& core() const { return core_; }

 private:
  core::ControlCore core_{};
};

}  // namespace auv::app
