// ControlCore.hpp — the whole control core as one pure step over explicit structs (docs/architecture.md §5):
//   measurement (decoded from the bus) → measurement filter (off unless configured) → reference → law →
//   thruster allocation → safe state → commands.
// The law is chosen by NnControllerParams::mode: the NN controller, its PD baseline (NnController) or
// computed torque (ComputedTorqueLaw, with a vehicle model the simulator passes to init). This is the one
// pipeline every law runs through. Shared unchanged by the firmware binary, the simulators and the tests.
// No heap after init, no exceptions, no OS headers; every loop inside is bounded by a compile-time size,
// except the sweep count of the fixed 8×8 Jacobi SVD, which is bounded by convergence
// (WeightedPseudoInverse.hpp).
#pragma once

#include <cstdint>

#include "core/Measurement.hpp"
#include "core/MeasurementFilter.hpp"
#include "core/Status.hpp"
#include "core/Types.hpp"
#include "core/allocation/ControlAllocator.hpp"
#include "core/allocation/ThrusterParams.hpp"
#include "core/ct/ComputedTorqueLaw.hpp"
#include "core/ct/CtModel.hpp"
#include "core/nn/NnController.hpp"
#include "core/nn/NnParams.hpp"
#include "core/reference/ReferenceGenerator.hpp"
#include "core/reference/ReferenceParams.hpp"

namespace auv::core {

struct CoreParams {
  NnControllerParams controller{};
  ReferenceParams reference{};
  ThrusterLayout thrusters{};
  AllocationParams allocation{};
};

/// Everything one tick produced: what goes on the bus (allocation.command) and the telemetry.
struct CoreOutput {
  std::uint64_t tick = 0U;            //!< tick this output answers
  ReferenceSample reference{};        //!< ηd, η̇d, η̈d used this tick
  ControllerOutput control{};         //!< τ requested, e, r, ‖Ŵ‖, ‖V̂‖
  AllocationResult allocation{};      //!< thrust [N], command [-1, 1], achieved wrench
  std::uint32_t faults = kFaultNone;  //!< union of controller and allocator FaultFlags
  bool safe_state = false;            //!< true: commands forced to zero this tick (fault)
  bool adaptation_held = false;       //!< true: the NN did not adapt this tick (anti-windup hold; NN/PD)
};

class ControlCore {
 public:
  /// Configure every stage. Returns false if the thruster layout is unusable (rank < 6) or the mode is
  /// kComputedTorque without a model. ct_model: the vehicle model of the computed-torque law (must outlive
  /// the core; ignored by the NN and PD laws; the firmware passes none). Call before the loop; the only place
  /// that may take time. Allocates nothing.
  [[nodiscard]] bool init(const CoreParams& params, const Vector6& initial_eta,
                          const CtModel* ct_model = nullptr);

  /// One control period. O(1): a fixed number of flops (see NnController.hpp, ComputedTorqueLaw.hpp and
  /// ControlAllocator.hpp). Faults that make τ untrustworthy (non-finite input or output, any law) force all
  /// commands to exactly zero at once and clear the allocator's rate memory — bypassing the rate limit,
  /// which exists to protect the thrusters, not to delay a stop.
  [[nodiscard]] const CoreOutput& step(const Measurement& measurement, std::uint64_t tick);

  /// Run-time thruster failure / recovery: the allocator rebuilds its pseudo-inverse without allocating.
  void setThrusterEnabled(int index, bool enabled) { allocator_.setThrusterEnabled(index, enabled); }
  /// Bit i set = thruster i out of the allocation (ControlAllocator::setDisabledThrusters).
  void setDisabledThrusters(ThrusterMask disabled) { allocator_.setDisabledThrusters(disabled); }
  /// Switch the reference to hold the given pose (smoothly, through the reference filter).
  void holdAt(const Vector6& eta) { reference_.holdAt(eta); }

  [[nodiscard]] const NnController& controller() const { return controller_; }
  [[nodiscard]] const ComputedTorqueLaw& computedTorque() const { return ct_; }
  [[nodiscard]] const ControlAllocator& allocator() const { return allocator_; }
  [[nodiscard]] const ReferenceGenerator& reference() const { return reference_; }
  [[nodiscard]] const CoreParams& params() const { return params_; }
  [[nodiscard]] const CoreOutput& last() const { return output_; }

 private:
  CoreParams params_{};
  ReferenceGenerator reference_{};
  MeasurementFilter filter_{};  //!< NnControllerParams::filter_*_cutoff_rad_s; off by default
  NnController controller_{};
  ComputedTorqueLaw ct_{};
  ControlAllocator allocator_{};
  CoreOutput output_{};
  bool adaptation_hold_ = false;  //!< the previous tick's allocation fell short: hold the weights this tick
};

}  // namespace auv::core
