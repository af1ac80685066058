// BlueRov2HeavyMismatch.hpp — a PlantMismatch applied to the BlueROV2 Heavy's runtime parameters (the
// Monte-Carlo campaign's plant draws, docs/campaign.md §2). The model keeps its CG at CO (its C_RB form
// relies on r_g = 0, BlueRov2Heavy.hpp), so a CG offset enters as the equivalent move of the CB: the
// restoring moment r_g·W − r_b·B is unchanged when r_b' = r_b − δ·W/B; the inertial coupling of an off-centre
// CG is not modelled for this vehicle.
#pragma once

#include "sim_host/plant/BlueRov2HeavyParams.hpp"
#include "sim_host/plant/PlantMismatch.hpp"

namespace auv::sim {

/// `params` perturbed by `mismatch`: mass (W and B with it), I_x/I_y/I_z, added mass and both damping
/// vectors scaled; CB moved by −δ·W/B horizontally and its height above the CG scaled by zg_scale. The
/// identity returns `params` unchanged bit for bit. O(1).
[[nodiscard]] BlueRov2HeavyParams withMismatch(const BlueRov2HeavyParams& params,
                                               const PlantMismatch& mismatch);

}  // namespace auv::sim
