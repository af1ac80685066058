// PlantMismatch.hpp — how far the simulated plant is from the nominal model the controllers are tuned on
// (the Monte-Carlo campaign's draws, docs/campaign.md §2). Scale factors and offsets applied once when a
// plant is built (NpsAuvHull, BlueRov2Heavy via applyMismatch); the default is the identity, and the
// identity leaves every product and sum of the nominal model bit for bit unchanged (x·1.0 = x, x + 0.0 = x
// in IEEE 754), so the nominal runs and their committed digests stay as they are.
#pragma once

#include "core/Types.hpp"

namespace auv::sim {

struct PlantMismatch {
  core::Scalar mass_scale = 1.0;  //!< rigid-body mass m (weight and buoyancy follow: still trimmed) [-]
  core::Vector3 inertia_scale{1.0, 1.0, 1.0};  //!< I_x, I_y, I_z each [-] (products of inertia nominal)
  core::Scalar added_mass_scale = 1.0;         //!< every added-mass term M_A [-]
  core::Scalar damping_scale = 1.0;  //!< every velocity-dependent hydrodynamic load (see docs/campaign.md §2)
  core::Scalar xg_offset_m = 0.0;    //!< CG moved forward by this [m]
  core::Scalar yg_offset_m = 0.0;    //!< CG moved to starboard by this [m]
  /// Vertical CG–CB distance (z_G − z_B, the lever of the roll/pitch restoring moment) scaled [-].
  core::Scalar zg_scale = 1.0;

  /// True when every factor is 1 and every offset 0 (the nominal plant).
  [[nodiscard]] bool isIdentity() const {
    return mass_scale == 1.0 && inertia_scale == core::Vector3(1.0, 1.0, 1.0) && added_mass_scale == 1.0 &&
           damping_scale == 1.0 && xg_offset_m == 0.0 && yg_offset_m == 0.0 && zg_scale == 1.0;
  }
};

}  // namespace auv::sim
