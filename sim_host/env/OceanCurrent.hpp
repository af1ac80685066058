// OceanCurrent.hpp — the water current the plant sees (docs/simulator.md §4): constant, or slowly varying
// with a first-order Gauss–Markov process on speed and direction (Fossen 2021 §10.3, ocean currents: V̇_c + μ
// V_c = w with V_min ≤ V_c ≤ V_max; here mean-reverting around a mean speed/direction), seeded and bounded.
// Outputs both the NED vector (BlueRov2Heavy) and MSS's (V_c, β_Vc, w_c) form, NpsCurrent (NPS AUV model).
// Note: MSS applies w_c along BODY z, the NED vector puts it along NED down; equal when level.
#pragma once

#include <cstdint>

#include "core/Types.hpp"
#include "sim_host/env/GaussianRng.hpp"
#include "sim_host/plant/NpsAuvTypes.hpp"

namespace auv::sim {

using core::Vector3;

enum class CurrentMode : std::uint8_t {
  kConstant,     //!< speed, direction, vertical fixed
  kGaussMarkov,  //!< speed and direction follow bounded first-order Gauss–Markov processes
};

struct OceanCurrentParams {
  CurrentMode mode = CurrentMode::kConstant;
  Scalar speed_m_s = 0.0;      //!< mean horizontal speed V_c [m/s], ≥ 0
  Scalar direction_rad = 0.0;  //!< mean direction β_Vc [rad]
  Scalar vertical_m_s = 0.0;   //!< w_c [m/s], NED down, constant in both modes
  // Gauss–Markov (mode kGaussMarkov). Each process x: dx = −(x − x̄)/T dt + σ √(2/T) dW (stationary std σ),
  // exact discretisation x⁺ = x̄ + (x − x̄) a + σ √(1 − a²) n, a = e^{−Δt/T}, n ~ N(0, 1); then clamped.
  Scalar speed_time_constant_s = 300.0;      //!< T of the speed process (1/μ) [s]
  Scalar speed_sigma_m_s = 0.05;             //!< stationary std of the speed [m/s]
  Scalar speed_min_m_s = 0.0;                //!< V_min [m/s], ≥ 0
  Scalar speed_max_m_s = 0.5;                //!< V_max [m/s]
  Scalar direction_time_constant_s = 300.0;  //!< T of the direction process [s]
  Scalar direction_sigma_rad = 0.1;          //!< stationary std of the direction [rad]
  Scalar direction_max_deviation_rad = 0.5;  //!< |β − β̄| bound [rad]
  std::uint64_t seed = 1;
};

class OceanCurrent {
 public:
  /// Restart: state at the mean values, next sample(t) starts the clock. Clamps the mean into the bounds.
  void init(const OceanCurrentParams& params);

  /// Advance the process to t_s [s] (in one exact step from the previous sample time; a t_s not after the
  /// previous one does not advance) and return the current in NED [m/s]:
  /// [V_c cos β_Vc, V_c sin β_Vc, w_c]. Same seed and same sample times → same values. O(1).
  Vector3 sample(Scalar t_s);

  /// As sample(t_s), in MSS form (V_c [m/s], β_Vc [rad] towards which the water flows, w_c [m/s]).
  NpsCurrent sampleMss(Scalar t_s);

  /// Current state without advancing.
  [[nodiscard]] const NpsCurrent& mss() const { return state_; }
  [[nodiscard]] Vector3 ned() const;

  /// NED vector of an MSS-form current: [V_c cos β_Vc, V_c sin β_Vc, w_c].
  [[nodiscard]] static Vector3 toNed(const NpsCurrent& c);

 private:
  void advance(Scalar t_s);

  OceanCurrentParams params_{};
  NpsCurrent state_{};
  GaussianRng rng_{};
  Scalar last_time_s_ = 0.0;
  bool started_ = false;
};

}  // namespace auv::sim
