// ControllerOutput.hpp — what one step of the trajectory-tracking controller hands to allocation and
// telemetry: the wrench in both frames plus the signals needed to judge the controller (errors, NN
// feed-forward, weight norms, faults). Plain data, fixed size.
#pragma once

#include <cstdint>

#include "core/Status.hpp"
#include "core/Types.hpp"

namespace auv::core {

struct ControllerOutput {
  Vector6 tau_body = Vector6::Zero();        //!< τ = J(η)ᵀ τ_η, body frame [N, N m]
  Vector6 tau_earth = Vector6::Zero();       //!< τ_η, earth-fixed [N, N m]
  Vector6 error = Vector6::Zero();           //!< e = ηd − η, roll and yaw wrapped to (−π, π] [m, rad]
  Vector6 filtered_error = Vector6::Zero();  //!< r = ė + Λe [m/s, rad/s]
  Vector6 nn_output = Vector6::Zero();       //!< f̂ = Ŵᵀσ̄ (earth-fixed) [N, N m]
  Scalar w_norm = 0.0;                       //!< ‖Ŵ‖_F after the update [-]
  Scalar v_norm = 0.0;                       //!< ‖V̂‖_F after the update [-]
  std::uint32_t faults = kFaultNone;         //!< FaultFlags
};

}  // namespace auv::core
