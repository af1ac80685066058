// SimNode.hpp — the plant side of one tick on the bus: publish the (noisy) navigation state as NavState,
// take ThrusterCmd frames, drive the thruster/ESC models and integrate the vehicle by RK4 over the control
// period. The same class serves the offline runner (in-process bus) and auv_sim (SocketCAN).
#pragma once

#include <cstdint>

#include "core/Types.hpp"
#include "hal/CanPort.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/ThrusterCmdCodec.hpp"
#include "sim_host/env/OceanCurrent.hpp"
#include "sim_host/env/SensorNoise.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/thruster/ThrusterBank.hpp"

namespace auv::sim {

struct SimNodeStats {
  std::uint64_t commands_applied = 0U;  //!< ThrusterCmd frames (Engaged) that reached the ESC models
  std::uint64_t standby_commands = 0U;  //!< ThrusterCmd frames with Readiness = Standby (zero thrust)
  hal::TxCounters tx{};                //!< NavState sends that were dropped (queue full) or refused
  std::uint32_t rx_unknown_id = 0U;
};

class SimNode {
 public:
  /// The plant model must outlive the node.
  SimNode(const Scenario& scenario, const PlantModel& plant, hal::CanPort& port);

  /// Sample the current and the sensors at tick k and send NavState{η̃, ν̃, k}. O(1).
  void publish(std::uint64_t tick);
  /// Drain ThrusterCmd frames (bounded) and hand fresh commands to the ESC models. O(frames).
  void receive(std::uint64_t tick);
  /// Integrate thrusters and vehicle from t_k to t_k + dt (plant_substeps RK4 steps). O(substeps).
  void advance(std::uint64_t tick);

  [[nodiscard]] const core::Vector6& eta() const { return eta_; }
  [[nodiscard]] const core::Vector6& nu() const { return nu_; }
  [[nodiscard]] const core::ThrusterVector& thrusts() const { return bank_.thrusts(); }
  [[nodiscard]] const core::Vector6& appliedWrench() const { return tau_; }   //!< last substep's B·f [N, N m]
  [[nodiscard]] const core::ThrusterVector& lastCommand() const { return command_; }
  [[nodiscard]] const CurrentSample& current() const { return current_; }
  [[nodiscard]] const core::Measurement& lastMeasurement() const { return measurement_; }
  [[nodiscard]] const protocol::RxCounters& commandCounters() const { return cmd_rx_.counters(); }
  [[nodiscard]] const SimNodeStats& stats() const { return stats_; }
  [[nodiscard]] double dt() const { return dt_s_; }

  static constexpr int kMaxFramesPerReceive = 64;

 private:
  [[nodiscard]] double timeOf(std::uint64_t tick) const { return static_cast<double>(tick) * dt_s_; }

  const PlantModel* plant_;
  hal::CanPort* port_;
  double dt_s_;
  int substeps_;
  int thruster_count_;
  core::EffectivenessMatrix b_;  //!< true geometry of the vehicle's thrusters
  ThrusterBank bank_{};
  bool current_enabled_;
  OceanCurrent ocean_{};
  SensorNoise noise_{};
  bool noise_enabled_ = false;  //!< any σ or bias non-zero
  protocol::RxChannel<protocol::ThrusterCmdCodec> cmd_rx_;
  protocol::AliveCounter nav_counter_{};

  core::Vector6 eta_;
  core::Vector6 nu_;
  core::Vector6 tau_ = core::Vector6::Zero();
  core::ThrusterVector command_ = core::ThrusterVector::Zero();
  CurrentSample current_{};
  core::Measurement measurement_{};
  SimNodeStats stats_{};
};

}  // namespace auv::sim
