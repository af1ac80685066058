// ControllerCheck.cpp — the rules of docs/nn-controller.md §11.5 for given gains (ControllerCheck.hpp).
#include "sim_host/tune/ControllerCheck.hpp"

#include <cmath>
#include <cstddef>

#include "core/allocation/ThrusterEffectiveness.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"
#include "sim_host/tune/LoopMargin.hpp"

namespace auv::tune {

int allocatorPseudoInverse(const core::ThrusterLayout& layout, const core::ThrusterVector& allocation_weights,
                           core::PseudoInverse& pinv) {
  const core::EffectivenessMatrix b = core::buildEffectiveness(layout);
  core::ThrusterVector inv_sqrt_w = core::ThrusterVector::Ones();
  for (int j = 0; j < layout.count; ++j) {
    inv_sqrt_w(j) = 1.0 / std::sqrt(allocation_weights(j));
  }
  pinv = core::PseudoInverse::Zero();
  return core::weightedPseudoInverse(b, inv_sqrt_w, core::firstThrustersMask(layout.count), pinv);
}

double integralFactor(int hidden_units) {
  return 1.0 + static_cast<double>(hidden_units) / 4.0;
}

ControllerCheck checkController(const core::NnControllerParams& p, int hidden_units,
                                const VehicleLoop& vehicle) {
  ControllerCheck out;
  out.pass = true;
  const double factor = integralFactor(hidden_units);
  for (int i = 0; i < core::kDof; ++i) {
    DofCheck& d = out.dof[static_cast<std::size_t>(i)];
    d.k_p_rad_s = p.inertia_scale(i) / vehicle.inertia(i) * p.kv(i);
    d.omega_i_rad_s = p.f_gain * factor / p.kv(i);
    const LoopParams nn{d.k_p_rad_s,
                        p.lambda(i),
                        d.omega_i_rad_s,
                        vehicle.lag_s,
                        vehicle.dt_s,
                        p.filter_eta_cutoff_rad_s(i),
                        p.filter_nu_cutoff_rad_s(i)};
    LoopParams pd = nn;
    pd.omega_i_rad_s = 0.0;
    d.omega_c_nn_rad_s = crossover_rad_s(nn);
    d.omega_c_pd_rad_s = crossover_rad_s(pd);
    d.phase_margin_nn_deg = phaseMargin_deg(nn, d.omega_c_nn_rad_s);
    d.phase_margin_pd_deg = phaseMargin_deg(pd, d.omega_c_pd_rad_s);
    LoopParams unfiltered = nn;
    unfiltered.eta_cutoff_rad_s = 0.0;
    unfiltered.nu_cutoff_rad_s = 0.0;
    d.filter_phase_deg = phaseMargin_deg(unfiltered, d.omega_c_nn_rad_s) - d.phase_margin_nn_deg;
    d.pd_margin_ceiling_deg = pdMarginCeiling_deg(nn);
    d.bound_lag_s = boundLag_s(nn);
    d.lag_bound = lagBound(nn);
    d.integral_ratio = d.omega_i_rad_s / d.omega_c_nn_rad_s;
    d.margin_nn_ok = d.phase_margin_nn_deg >= vehicle.min_phase_margin_deg;
    d.margin_pd_ok = d.phase_margin_pd_deg >= vehicle.min_phase_margin_deg;
    d.lag_bound_ok = d.lag_bound < 1.0;
    d.rule4_ok = d.integral_ratio <= kRule4MaxRatio * (1.0 + kRule4Rounding);
    out.pass = out.pass && d.margin_nn_ok && d.margin_pd_ok && d.lag_bound_ok && d.rule4_ok;
  }
  out.wrench = wrenchNoise(vehicle.noise, p, vehicle.dt_s);
  out.noise = checkNoise(vehicle.layout, vehicle.thruster_names, vehicle.pinv, vehicle.dt_s,
                         out.wrench.sigma_tau, out.wrench.tick_tau);
  for (const ThrusterNoise& t : out.noise) {
    out.pass = out.pass && t.rate_ok && t.range_ok;
  }
  return out;
}

}  // namespace auv::tune
