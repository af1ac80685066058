// Types.hpp — the fixed-size vocabulary of the control core: DOF count, vectors, matrices, capacities.
// Everything in firmware/core is built on these; nothing in the core uses a dynamic-size Eigen type.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace auv::core {

using Scalar = double;  // Cortex-M7 (fpv5-d16) and every Linux target have double-precision FPUs.

inline constexpr int kDof = 6;           //!< [x y z φ θ ψ] / [u v w p q r] / [X Y Z K M N]
inline constexpr int kMaxThrusters = 8;  //!< compile-time capacity of the allocation stage

using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
using Vector6 = Eigen::Matrix<Scalar, kDof, 1>;
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
using Matrix6 = Eigen::Matrix<Scalar, kDof, kDof>;
using ThrusterVector = Eigen::Matrix<Scalar, kMaxThrusters, 1>;
using EffectivenessMatrix = Eigen::Matrix<Scalar, kDof, kMaxThrusters>;  //!< B: thrust [N] → wrench

/// Indices into η (earth-fixed pose) and ν (body velocity). Fossen's notation.
enum Dof : int { kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

}  // namespace auv::core
