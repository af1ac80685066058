// SquareWave.cpp — per-DOF square wave levels (definition and edge convention in the header).
#include "core/reference/SquareWave.hpp"

#include <cmath>

namespace auv::core {

void SquareWave::init(const SquareWaveParams& params) {
  params_ = params;
  for (int i = 0; i < kDof; ++i) {
    if (!(params_.period_s(i) > kMinSquareWavePeriod_s)) {  // also catches NaN
      params_.period_s(i) = kMinSquareWavePeriod_s;
    }
  }
}

Scalar SquareWave::unitWave(Scalar cycles) {
  const Scalar frac = cycles - std::floor(cycles);  // exact in binary floating point, in [0, 1)
  return frac < 0.5 ? 1.0 : -1.0;
}

Vector6 SquareWave::level(Scalar t_s) const {
  Vector6 out;
  for (int i = 0; i < kDof; ++i) {
    out(i) =
        params_.offset(i) + params_.amplitude(i) * unitWave((t_s + params_.phase_s(i)) / params_.period_s(i));
  }
  return out;
}

}  // namespace auv::core
