// ThrusterBank.cpp — see ThrusterBank.hpp.
#include "sim_host/thruster/ThrusterBank.hpp"

#include <algorithm>

namespace auv::sim {

void ThrusterBank::init(const core::ThrusterLayout& layout, ThrusterDynamics dynamics, Scalar time_constant_s,
                        Scalar command_timeout_s) {
  init(layout, dynamics, time_constant_s, command_timeout_s, core::ThrusterVector::Ones());
}

void ThrusterBank::init(const core::ThrusterLayout& layout, ThrusterDynamics dynamics, Scalar time_constant_s,
                        Scalar command_timeout_s, const core::ThrusterVector& thrust_gain) {
  std::array<ThrusterModelParams, core::kMaxThrusters> params{};
  for (std::size_t i = 0; i < params.size(); ++i) {
    params[i].thruster = layout.thrusters[i];
    params[i].dynamics = dynamics;
    params[i].time_constant_s = time_constant_s;
    params[i].command_timeout_s = command_timeout_s;
    params[i].thrust_gain = thrust_gain[static_cast<Eigen::Index>(i)];
  }
  init(params, layout.count);
}

void ThrusterBank::init(const std::array<ThrusterModelParams, core::kMaxThrusters>& params, int count) {
  count_ = std::clamp(count, 0, core::kMaxThrusters);
  for (std::size_t i = 0; i < models_.size(); ++i) {
    models_[i].init(params[i]);
  }
  thrusts_.setZero();
}

void ThrusterBank::setCommands(const core::ThrusterVector& commands, Scalar now_s) {
  for (int i = 0; i < count_; ++i) {
    models_[static_cast<std::size_t>(i)].setCommand(commands[i], now_s);
  }
}

void ThrusterBank::setCommand(int index, Scalar command, Scalar now_s) {
  if (index < 0 || index >= count_) {
    return;
  }
  models_[static_cast<std::size_t>(index)].setCommand(command, now_s);
}

const core::ThrusterVector& ThrusterBank::step(Scalar now_s, Scalar dt_s) {
  thrusts_.setZero();
  for (int i = 0; i < count_; ++i) {
    thrusts_[i] = models_[static_cast<std::size_t>(i)].step(now_s, dt_s);
  }
  return thrusts_;
}

core::Vector6 ThrusterBank::wrench(const core::EffectivenessMatrix& b) const {
  return b * thrusts_;
}

}  // namespace auv::sim
