// ThrusterBank.hpp — all thrusters of a vehicle as the simulator sees them: one ThrusterModel per thruster
// (up to core::kMaxThrusters, fixed storage), commands in, thrust vector and body wrench τ = B·T out.
#pragma once

#include <array>

#include "core/Types.hpp"
#include "core/allocation/ThrusterParams.hpp"
#include "sim_host/thruster/ThrusterModel.hpp"

namespace auv::sim {

class ThrusterBank {
 public:
  /// Same dynamics, time constant and timeout for every thruster of the layout. count is clamped to
  /// [0, kMaxThrusters].
  void init(const core::ThrusterLayout& layout, ThrusterDynamics dynamics, Scalar time_constant_s,
            Scalar command_timeout_s);
  /// Same, with thruster i giving thrust_gain[i] times its curve's thrust (ThrusterModelParams::thrust_gain).
  void init(const core::ThrusterLayout& layout, ThrusterDynamics dynamics, Scalar time_constant_s,
            Scalar command_timeout_s, const core::ThrusterVector& thrust_gain);
  /// Individual parameters; the first `count` entries are used.
  void init(const std::array<ThrusterModelParams, core::kMaxThrusters>& params, int count);

  /// Fresh commands for thrusters 0 … count−1 at now_s [s]. O(count).
  void setCommands(const core::ThrusterVector& commands, Scalar now_s);
  /// Fresh command for one thruster (e.g. one bus frame per ESC); out-of-range index is ignored. O(1).
  void setCommand(int index, Scalar command, Scalar now_s);

  /// Advance every thruster over [now_s, now_s + dt_s]; returns the thrusts [N] (zero beyond count).
  const core::ThrusterVector& step(Scalar now_s, Scalar dt_s);

  [[nodiscard]] const core::ThrusterVector& thrusts() const { return thrusts_; }
  /// τ = B·T [X Y Z (N), K M N (N m)] for the last thrusts; B maps thrust along each `direction`.
  [[nodiscard]] core::Vector6 wrench(const core::EffectivenessMatrix& b) const;

  [[nodiscard]] int count() const { return count_; }
  /// Model i, 0 ≤ i < count (asserted by the caller).
  [[nodiscard]] const ThrusterModel& model(int i) const { return models_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] ThrusterModel& model(int i) { return models_[static_cast<std::size_t>(i)]; }

 private:
  std::array<ThrusterModel, core::kMaxThrusters> models_{};
  core::ThrusterVector thrusts_ = core::ThrusterVector::Zero();
  int count_ = 0;
};

}  // namespace auv::sim
