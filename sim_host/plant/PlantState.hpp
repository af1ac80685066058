// PlantState.hpp — the state both wrench-driven plants integrate (NpsAuvWrench, BlueRov2Heavy) and the
// closed loop's PlantModel works on.
#pragma once

#include "core/Types.hpp"

namespace auv::sim {

/// [η; ν] = [x y z φ θ ψ | u v w p q r] ([m], [rad], [m/s], [rad/s]).
using State12 = Eigen::Matrix<core::Scalar, 12, 1>;

}  // namespace auv::sim
