// BlueRov2HeavyMismatch.cpp — see BlueRov2HeavyMismatch.hpp.
#include "sim_host/plant/BlueRov2HeavyMismatch.hpp"

namespace auv::sim {

BlueRov2HeavyParams withMismatch(const BlueRov2HeavyParams& params, const PlantMismatch& mismatch) {
  BlueRov2HeavyParams p = params;
  p.mass_kg = params.mass_kg * mismatch.mass_scale;
  p.weight_n = params.weight_n * mismatch.mass_scale;  // still trimmed: W/B as identified
  p.buoyancy_n = params.buoyancy_n * mismatch.mass_scale;
  p.inertia_kg_m2 = params.inertia_kg_m2.cwiseProduct(mismatch.inertia_scale);
  p.added_mass = params.added_mass * mismatch.added_mass_scale;
  p.linear_damping = params.linear_damping * mismatch.damping_scale;
  p.quadratic_damping = params.quadratic_damping * mismatch.damping_scale;
  // CG at CO in this model: a CG offset δ is the CB moved by −δ·W/B (same restoring moment); the vertical
  // CG–CB distance (z_G − z_B = −z_B) scaled by zg_scale.
  const Scalar w_over_b = p.weight_n / p.buoyancy_n;
  p.cb_m.x() = params.cb_m.x() - mismatch.xg_offset_m * w_over_b;
  p.cb_m.y() = params.cb_m.y() - mismatch.yg_offset_m * w_over_b;
  p.cb_m.z() = params.cb_m.z() * mismatch.zg_scale;
  return p;
}

}  // namespace auv::sim
