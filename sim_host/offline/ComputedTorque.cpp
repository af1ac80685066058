// ComputedTorque.cpp — see ComputedTorque.hpp.
#include "sim_host/offline/ComputedTorque.hpp"

namespace auv::sim {

Vector6 PlantCtModel::unforcedAcceleration(const Vector6& eta, const Vector6& nu) const {
  return plant_->nuDot(eta, nu, Vector6::Zero(), *current_);
}

}  // namespace auv::sim
