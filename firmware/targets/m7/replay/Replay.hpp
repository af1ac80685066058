// Replay.hpp — one deterministic closed-loop run of the real controller node, compiled unchanged for the
// host (tests/m7/M7ReplayTest.cpp) and for the bare-metal Cortex-M7 image (firmware/targets/m7/main), so the
// two can be compared row by row (docs/m7-image.md):
//
//   per 1 ms step k:  FixedPlant → NavState{tick k} (+ EStopArm Disarm at k = 0, Arm at k = kArmStep;
//                     EscFeedback every 10 ms, reporting thruster T1 failed from kReplayEscFaultStep on)
//                     → ReplayPort (in-memory CAN port) → app::ControllerNode::tick (lock-step)
//                     → ThrusterCmd frame → decode → core::commandToThrust → B·thrust → FixedPlant.
//
// Everything the node sees goes through the real CAN codec (fixed-point NavState, CRC, alive counters), the
// real supervisor (boot → disarmed → armed on the Disarm→Arm edge) and the real control core with the
// npsauv_paper firmware configuration (ReplayParams.hpp, generated from config/firmware/npsauv_paper.toml).
// OS-free: no heap, no exceptions, no I/O; fixed-size storage, every loop bounded by a constant.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "app/ControlLaw.hpp"
#include "app/ControllerNode.hpp"
#include "core/ControlCore.hpp"
#include "hal/CanPort.hpp"

namespace auv::m7 {

inline constexpr int kReplaySteps = 2000;      //!< 2 s of the 1 kHz loop (ours: long enough to arm and adapt)
inline constexpr int kReplayRecordEvery = 10;  //!< one table row per 10 steps (keeps the table ~20 KB)
inline constexpr int kReplayRows = kReplaySteps / kReplayRecordEvery;
inline constexpr std::uint32_t kReplayArmStep = 50U;  //!< Arm at 50 ms, as auv_sim's operator (README)
inline constexpr std::uint64_t kReplayPeriodNs = 1'000'000U;  //!< 1 kHz (controller dt_s = 0.001 s)
/// Thruster T1 (slot 0) fails at 1.0 s, as in config/scenarios/npsauv_paper_esc_fault.toml: from then on it
/// gives no thrust and the EscFeedback (every 10 ms, config/can/README.md) reports it, so the allocator
/// rebuilds its pseudo-inverse at run time (the SVD path) on both host and target.
inline constexpr std::uint32_t kReplayEscFaultStep = 1000U;
inline constexpr std::uint8_t kReplayEscFaultMask = 0x01U;
inline constexpr std::uint32_t kReplayEscEvery = 10U;  //!< EscFeedback period [steps]

/// One recorded row: what the node sent and where the plant was, after step `step`.
struct ReplayRow {
  std::uint32_t step = 0U;      //!< loop iteration = NavState tick [1 ms]
  std::uint8_t state = 0U;      //!< app::SupervisorState after the tick
  std::uint8_t readiness = 0U;  //!< protocol::ThrusterReadiness of the ThrusterCmd sent
  std::array<std::int16_t, core::kMaxThrusters> wire{};  //!< ThrusterCmd command fields [1/32767]
  std::array<double, core::kMaxThrusters> command{};  //!< NodeTelemetry::command (gated law output) [-1, 1]
  double w_norm = 0.0;                                //!< ‖Ŵ‖_F after the step [-]
  double v_norm = 0.0;                                //!< ‖V̂‖_F after the step [-]
  std::array<double, core::kDof> eta{};               //!< plant pose after the step [m, m, m, rad, rad, rad]
};

using ReplayTable = std::array<ReplayRow, static_cast<std::size_t>(kReplayRows)>;

/// A free-running counter for timing (the M7 image's SysTick-based instruction counter); nullptr = none.
using CycleCounter = std::uint32_t (*)();

/// Cost of the steps the law actually ran (armed), in counter units (instructions on the M7 image).
struct ReplayTiming {
  std::uint32_t law_steps = 0U;   //!< core steps measured
  std::uint64_t law_total = 0U;   //!< Σ per core step (ControlCore::step through the law)
  std::uint32_t law_max = 0U;     //!< worst core step
  std::uint32_t resets = 0U;      //!< law resets measured (ControlCore::init on arming)
  std::uint32_t reset_max = 0U;   //!< worst reset
  std::uint32_t node_ticks = 0U;  //!< node iterations measured (armed ones)
  std::uint64_t node_total = 0U;  //!< Σ per ControllerNode::tick (drain, supervisor, law, encode, send)
  std::uint32_t node_max = 0U;    //!< worst node iteration
};

/// The firmware's law (the control core), as app::CoreControlLaw, for images without a heap:
/// app::ControlLaw has a public virtual destructor (sim_host/offline owns laws through
/// std::unique_ptr<ControlLaw>), so every concrete law's vtable holds a deleting destructor that calls
/// operator delete. Declaring the class's own operator delete makes that vtable entry resolve here instead
/// of to the global operator delete, which the image's link fence forbids; objects of this class are never
/// allocated (operator new is deleted) and never deleted, so the body is unreachable and traps.
/// Behaviour is app::CoreControlLaw's (tests/m7/M7ReplayTest.cpp runs both and requires equal tables);
/// step() and reset() additionally time ControlCore::step and ControlCore::init with the optional counter.
class ReplayCoreLaw final : public app::ControlLaw {
 public:
  explicit ReplayCoreLaw(CycleCounter counter) : counter_(counter) {}
  [[nodiscard]] bool init(const core::CoreParams& params, const core::Vector6& initial_eta) {
    params_ = params;
    return core_.init(params_, initial_eta);
  }
  [[nodiscard]] bool reset(const core::Vector6& eta) override;
  void setFaultedThrusters(std::uint8_t mask) override {
    faulted_ = mask;
    core_.setDisabledThrusters(faulted_);
  }
  [[nodiscard]] const core::CoreOutput& step(const core::Measurement& measurement,
                                             std::uint64_t tick) override;
  [[nodiscard]] const ReplayTiming& timing() const { return timing_; }
  ReplayTiming& timing() { return timing_; }

  static void* operator new(std::size_t) = delete;
  // NOLINTNEXTLINE(misc-new-delete-overloads): operator new is deleted above; see the class comment.
  static void operator delete(void* /*unused*/) { __builtin_trap(); }

 private:
  CycleCounter counter_;
  core::CoreParams params_{};
  core::ControlCore core_{};
  std::uint8_t faulted_ = 0U;
  ReplayTiming timing_{};
};

/// In-memory CAN port of fixed capacity: the replay queues the frames the node will read this step and
/// keeps the frames the node sends (the newest ThrusterCmd; ControllerStatus is only counted). The same
/// class-scope operator new/delete as ReplayCoreLaw, for the same reason (hal::CanPort's virtual destructor).
class ReplayPort final : public hal::CanPort {
 public:
  static constexpr std::size_t kRxCapacity = 4U;  //!< NavState + EStopArm per step, with room to spare

  /// Queue a frame for the node's next receive(); false when full. O(1).
  bool push(const hal::CanFrame& frame);
  [[nodiscard]] hal::IoResult send(const hal::CanFrame& frame) override;
  [[nodiscard]] hal::IoResult receive(hal::CanFrame& frame) override;
  [[nodiscard]] hal::CanPortStatus status() const override;
  /// No kernel, nothing to filter or open: every frame the replay queues is the node's.
  [[nodiscard]] bool configure(std::span<const hal::CanIdFilter> /*filters*/) override { return true; }
  [[nodiscard]] bool activate() override { return true; }
  /// The replay queues a step's frames before the node runs: nothing to wait for.
  [[nodiscard]] hal::WaitResult waitReadable(std::uint64_t /*timeout_ns*/) override {
    return rx_count_ > 0U ? hal::WaitResult::kReadable : hal::WaitResult::kTimeout;
  }
  bool service(std::uint64_t /*now_ns*/) override { return true; }

  /// Take the ThrusterCmd sent since the last call (false when none). O(1).
  bool takeCommand(hal::CanFrame& frame);
  [[nodiscard]] std::uint32_t statusFrames() const { return status_frames_; }

  static void* operator new(std::size_t) = delete;
  // NOLINTNEXTLINE(misc-new-delete-overloads): operator new is deleted above; see the class comment.
  static void operator delete(void* /*unused*/) { __builtin_trap(); }

 private:
  std::array<hal::CanFrame, kRxCapacity> rx_{};
  std::size_t rx_head_ = 0U;
  std::size_t rx_count_ = 0U;
  hal::CanFrame cmd_{};
  bool have_cmd_ = false;
  std::uint32_t status_frames_ = 0U;
  std::uint32_t dropped_ = 0U;
};

/// The small fixed plant: six decoupled rigid-body axes with diagonal inertia and linear damping,
///   M ν̇ = τ − D ν,  η̇ = J(η) ν  (core::jacobian),  forward Euler at 1 ms,
/// τ = B·thrust from the ThrusterCmd the node sent (core::commandToThrust, zero unless Engaged).
/// M_ii: the NPS AUV II rigid-body + added mass of firmware/core/reference/ReferenceParams.hpp (table
/// column M_ii) [kg, kg, kg, kg m², kg m², kg m²]; D = M / 10 s (ours: a 10 s velocity time constant).
/// Not a validation plant (sim_host has those): it only closes the loop the same way on host and target.
struct FixedPlant {
  core::Vector6 eta = core::Vector6::Zero();  //!< [m, rad]
  core::Vector6 nu = core::Vector6::Zero();   //!< [m/s, rad/s]
  void step(const core::Vector6& tau_body, double dt_s);
};

/// Outcome of runReplay.
struct ReplayResult {
  bool ok = false;                   //!< the node armed and every step got its ThrusterCmd
  std::uint32_t armed_steps = 0U;    //!< steps the node was armed
  std::uint32_t status_frames = 0U;  //!< ControllerStatus frames the node sent
  ReplayTiming node_timing{};        //!< node_* fields filled (armed iterations)
};

/// Receives each recorded row (kReplayRows per run, in step order); `context` is the caller's.
using RowSink = void (*)(const ReplayRow& row, void* context);

/// Run the replay: `law` must already be initialised (ReplayParams.hpp values); `layout` is the same
/// layout the law uses (the plant turns commands into thrust with it). Hands every kReplayRecordEvery-th
/// step to `sink`. `node_counter` times ControllerNode::tick while armed (nullptr: no timing).
/// O(kReplaySteps).
[[nodiscard]] ReplayResult runReplay(app::ControlLaw& law, const core::ThrusterLayout& layout,
                                     const app::ControllerNodeConfig& node_config, CycleCounter node_counter,
                                     RowSink sink, void* context);

/// Host convenience: the rows into a table (row i = step (i + 1)·kReplayRecordEvery − 1).
[[nodiscard]] ReplayResult runReplay(app::ControlLaw& law, const core::ThrusterLayout& layout,
                                     const app::ControllerNodeConfig& node_config, ReplayTable& out);

}  // namespace auv::m7
