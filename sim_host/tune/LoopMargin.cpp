// LoopMargin.cpp — crossover and phase margin of the linearised loop (LoopMargin.hpp,
// docs/nn-controller.md §11.1).
#include "sim_host/tune/LoopMargin.hpp"

#include <cmath>
#include <complex>
#include <numbers>

namespace auv::tune {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kLowestOmega_rad_s = 1e-6;  // bisection bracket, far outside any vehicle loop
constexpr double kHighestOmega_rad_s = 1e6;
constexpr int kBisectionSteps = 200;  // log-bracket of 27 octaves halved 200 times: exact to rounding

/// F(jω) = 1/(1 + jω/ω_f), 1 when the filter is off.
std::complex<double> lowPass(double cutoff_rad_s, double w) {
  return cutoff_rad_s > 0.0 ? 1.0 / std::complex<double>(1.0, w / cutoff_rad_s) : 1.0;
}

bool sameCutoff(const LoopParams& loop) {
  return loop.eta_cutoff_rad_s == loop.nu_cutoff_rad_s;
}

/// The lead term jω·F_ν + Λ·F_η for different η and ν cutoffs.
std::complex<double> lead(const LoopParams& loop, double w) {
  return std::complex<double>(0.0, w) * lowPass(loop.nu_cutoff_rad_s, w) +
         loop.lambda_per_s * lowPass(loop.eta_cutoff_rad_s, w);
}

}  // namespace

double loopGainPerKp(const LoopParams& loop, double omega_rad_s) {
  const double w = omega_rad_s;
  const double integral = std::sqrt(1.0 + (loop.omega_i_rad_s * loop.omega_i_rad_s) / (w * w));
  const double lag = std::sqrt(1.0 + w * w * loop.lag_s * loop.lag_s);
  if (!sameCutoff(loop)) {
    return integral * std::abs(lead(loop, w)) / (w * w * lag);
  }
  const double lead_mag = std::sqrt(w * w + loop.lambda_per_s * loop.lambda_per_s);
  const double filter = loop.eta_cutoff_rad_s > 0.0 ? std::hypot(1.0, w / loop.eta_cutoff_rad_s) : 1.0;
  return integral * lead_mag / (w * w * lag * filter);
}

double crossover_rad_s(const LoopParams& loop) {
  double lo = std::log(kLowestOmega_rad_s);
  double hi = std::log(kHighestOmega_rad_s);
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (loop.k_p_rad_s * loopGainPerKp(loop, std::exp(mid)) > 1.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return std::exp(0.5 * (lo + hi));
}

double phaseMargin_deg(const LoopParams& loop, double omega_c_rad_s) {
  const double w = omega_c_rad_s;
  const double common = std::atan(w * loop.lag_s) + std::atan(loop.omega_i_rad_s / w) + w * loop.delay_s;
  if (!sameCutoff(loop)) {
    return kRadToDeg * (std::arg(lead(loop, w)) - common);
  }
  const double filter = loop.eta_cutoff_rad_s > 0.0 ? std::atan(w / loop.eta_cutoff_rad_s) : 0.0;
  return 90.0 - kRadToDeg * (std::atan(w * loop.lag_s) + std::atan(loop.lambda_per_s / w) +
                             std::atan(loop.omega_i_rad_s / w) + w * loop.delay_s + filter);
}

double kpForCrossover_rad_s(const LoopParams& loop_without_kp, double omega_c_rad_s) {
  return 1.0 / loopGainPerKp(loop_without_kp, omega_c_rad_s);
}

double boundLag_s(const LoopParams& loop) {
  const bool filtered = sameCutoff(loop) && loop.eta_cutoff_rad_s > 0.0;
  return loop.lag_s + (filtered ? 1.0 / loop.eta_cutoff_rad_s : 0.0);
}

double lagBound(const LoopParams& loop) {
  return boundLag_s(loop) * (loop.lambda_per_s + loop.omega_i_rad_s);
}

double pdMarginCeiling_deg(const LoopParams& loop) {
  const double lt = loop.lambda_per_s * boundLag_s(loop);
  return kRadToDeg * std::asin((1.0 - lt) / (1.0 + lt));
}

}  // namespace auv::tune
