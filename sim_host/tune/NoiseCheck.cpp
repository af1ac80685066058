// NoiseCheck.cpp — rule 5 per thruster (NoiseCheck.hpp, docs/nn-controller.md §11.5).
#include "sim_host/tune/NoiseCheck.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace auv::tune {

std::vector<ThrusterNoise> checkNoise(const core::ThrusterLayout& layout,
                                      const std::vector<std::string>& names, const core::PseudoInverse& pinv,
                                      double dt_s, const core::Vector6& sigma_tau,
                                      const core::Vector6& tick_tau) {
  std::vector<ThrusterNoise> out;
  for (int j = 0; j < layout.count && j < core::kMaxThrusters; ++j) {
    const core::ThrusterParams& t = layout.thrusters[static_cast<std::size_t>(j)];
    double white_var = 0.0;  // [N²]
    double tick_var = 0.0;   // [N²]
    for (int i = 0; i < core::kDof; ++i) {
      const double white = pinv(j, i) * sigma_tau(i);
      const double tick = pinv(j, i) * tick_tau(i);
      white_var += white * white;
      tick_var += tick * tick;
    }
    ThrusterNoise n;
    const auto index = static_cast<std::size_t>(j);
    n.name =
        index < names.size() && !names[index].empty() ? names[index] : "thruster[" + std::to_string(j) + "]";
    n.sigma_n = std::sqrt(white_var);
    n.tick_change_n = std::sqrt(tick_var);
    n.rate_window_n = t.rate_limit_n_per_s * dt_s;
    n.limit_n = std::min(t.max_forward_thrust_n, t.max_reverse_thrust_n);
    n.rate_ok = n.rate_window_n <= 0.0 || n.tick_change_n <= kNoiseRateWindowFraction * n.rate_window_n;
    n.range_ok = kNoiseRangeSigmas * n.sigma_n <= kNoiseRangeFraction * n.limit_n;
    out.push_back(n);
  }
  return out;
}

}  // namespace auv::tune
