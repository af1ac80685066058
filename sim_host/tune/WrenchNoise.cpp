// WrenchNoise.cpp — the navigation noise at the commanded wrench (WrenchNoise.hpp).
#include "sim_host/tune/WrenchNoise.hpp"

#include <cmath>

#include "sim_host/tune/FilteredNoise.hpp"

namespace auv::tune {

WrenchNoise wrenchNoise(const NavigationNoise& n, const core::NnControllerParams& p, double dt_s) {
  WrenchNoise out;
  for (int i = 0; i < core::kDof; ++i) {
    const double lambda = p.lambda(i);
    const double a_eta = filterAlpha(p.filter_eta_cutoff_rad_s(i), dt_s);
    const double a_nu = filterAlpha(p.filter_nu_cutoff_rad_s(i), dt_s);
    const double phi_eta = std::exp(-dt_s / n.eta_drift_tau_s(i));  // drift's lag-one correlation
    const double phi_nu = std::exp(-dt_s / n.nu_drift_tau_s(i));
    out.sigma_r_unfiltered(i) = std::hypot(n.nu_sigma(i), lambda * n.eta_sigma(i));
    out.sigma_r(i) =
        std::hypot(filteredRms(n.nu_sigma(i), a_nu), lambda * filteredRms(n.eta_sigma(i), a_eta));
    const double white_nu = filteredTickChange(n.nu_sigma(i), a_nu);
    const double white_eta = filteredTickChange(n.eta_sigma(i), a_eta);
    const double drift_nu = filteredTickChange(n.nu_drift_sigma(i), a_nu, phi_nu);
    const double drift_eta = filteredTickChange(n.eta_drift_sigma(i), a_eta, phi_eta);
    out.tick_r(i) = std::sqrt(white_nu * white_nu + drift_nu * drift_nu +
                              lambda * lambda * (white_eta * white_eta + drift_eta * drift_eta));
    const double gain = p.inertia_scale(i) * p.kv(i);  // [N s/m, N m s/rad]
    out.sigma_tau(i) = gain * out.sigma_r(i);
    out.tick_tau(i) = gain * out.tick_r(i);
  }
  return out;
}

}  // namespace auv::tune
