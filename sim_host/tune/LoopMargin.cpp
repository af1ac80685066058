// LoopMargin.cpp — crossover and phase margin of the linearised loop (LoopMargin.hpp,
// docs/nn-controller.md §11.1).
#include "sim_host/tune/LoopMargin.hpp"

#include <cmath>
#include <numbers>

namespace auv::tune {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kLowestOmega_rad_s = 1e-6;  // bisection bracket, far outside any vehicle loop
constexpr double kHighestOmega_rad_s = 1e6;
constexpr int kBisectionSteps = 200;  // log-bracket of 27 octaves halved 200 times: exact to rounding

}  // namespace

double loopGainPerKp(const LoopParams& loop, double omega_rad_s) {
  const double w = omega_rad_s;
  const double integral = std::sqrt(1.0 + (loop.omega_i_rad_s * loop.omega_i_rad_s) / (w * w));
  const double lead = std::sqrt(w * w + loop.lambda_per_s * loop.lambda_per_s);
  const double lag = std::sqrt(1.0 + w * w * loop.lag_s * loop.lag_s);
  return integral * lead / (w * w * lag);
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
  return 90.0 - kRadToDeg * (std::atan(w * loop.lag_s) + std::atan(loop.lambda_per_s / w) +
                             std::atan(loop.omega_i_rad_s / w) + w * loop.delay_s);
}

double kpForCrossover_rad_s(const LoopParams& loop_without_kp, double omega_c_rad_s) {
  return 1.0 / loopGainPerKp(loop_without_kp, omega_c_rad_s);
}

double lagBound(const LoopParams& loop) {
  return loop.lag_s * (loop.lambda_per_s + loop.omega_i_rad_s);
}

double pdMarginCeiling_deg(const LoopParams& loop) {
  const double lt = loop.lambda_per_s * loop.lag_s;
  return kRadToDeg * std::asin((1.0 - lt) / (1.0 + lt));
}

}  // namespace auv::tune
