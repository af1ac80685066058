// ControllerCheck.hpp — the rules of docs/nn-controller.md §11.5 evaluated for given gains: an existing
// controller file (auv_tune check, docs/gain-design.md §5) or a design candidate (GainDesign.cpp uses the
// same evaluation, so a file the tool designed passes its own check). Per DOF, with the loop of
// LoopMargin.hpp (measurement filter included when the gains have one):
//   K_P = (S_i/M_ii)·Kv_i, ω_I = F·(1 + N_h/4)/Kv_i, the NN and PD crossovers and phase margins
//   (≥ min_phase_margin_deg, rule 2), the hard bound T_b·(Λ + ω_I) < 1 (rule 3, §11.1), and rule 4
//   ω_I/ω_c ≤ 0.2 (1/ω_I ≥ 5/ω_c);
// per thruster, rule 5 on the filtered noise (WrenchNoise.hpp, NoiseCheck.hpp). Pure, O(kDof·kMaxThrusters)
// plus the crossovers' fixed bisections.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterParams.hpp"
#include "core/nn/NnParams.hpp"
#include "sim_host/tune/NavigationNoise.hpp"
#include "sim_host/tune/NoiseCheck.hpp"
#include "sim_host/tune/WrenchNoise.hpp"

namespace auv::tune {

/// Rule 4 of docs/nn-controller.md §11.5: ω_I ≤ 0.2·ω_c [-].
inline constexpr double kRule4MaxRatio = 0.2;
/// Rule 4 is met within 1 %: the design rounds F and S/M to 3 significant digits, which moves ω_I/ω_c by up
/// to ≈ 1 % around the 0.2 it aims at (docs/gain-design.md §2, step 3) [-].
inline constexpr double kRule4Rounding = 0.01;

/// The vehicle the gains are evaluated on.
struct VehicleLoop {
  core::Vector6 inertia = core::Vector6::Zero();  //!< M_ii, rigid body + added mass [kg ×3, kg m² ×3]
  core::ThrusterLayout layout{};                  //!< B, limits, rate limits
  core::PseudoInverse pinv = core::PseudoInverse::Zero();  //!< the allocator's B⁺ (allocatorPseudoInverse)
  std::vector<std::string> thruster_names;                 //!< for the report (optional)
  double dt_s = 0.001;                                     //!< control period = loop delay τ_d [s]
  double lag_s = 0.1;                                      //!< slowest credible thruster lag T [s]
  NavigationNoise noise{};
  double min_phase_margin_deg = 45.0;  //!< rule 2's budget [deg]
};

/// One DOF's loop figures and verdicts.
struct DofCheck {
  double k_p_rad_s = 0.0;              //!< (S_i/M_ii)·Kv_i [rad/s]
  double omega_i_rad_s = 0.0;          //!< F·(1 + N_h/4)/Kv_i [rad/s]
  double omega_c_nn_rad_s = 0.0;       //!< |L(jω)| = 1 with the NN [rad/s]
  double omega_c_pd_rad_s = 0.0;       //!< the same for PD (ω_I = 0) [rad/s]
  double phase_margin_nn_deg = 0.0;    //!< [deg]
  double phase_margin_pd_deg = 0.0;    //!< [deg]
  double filter_phase_deg = 0.0;       //!< what the measurement filter costs at the NN crossover [deg]
  double pd_margin_ceiling_deg = 0.0;  //!< asin((1 − ΛT_b)/(1 + ΛT_b)) [deg]
  double bound_lag_s = 0.0;            //!< T_b: T, plus 1/ω_f with one filter cutoff (LoopMargin.hpp) [s]
  double lag_bound = 0.0;              //!< T_b·(Λ + ω_I) [-]
  double integral_ratio = 0.0;         //!< ω_I/ω_c(NN) [-]
  bool margin_nn_ok = false;
  bool margin_pd_ok = false;
  bool lag_bound_ok = false;
  bool rule4_ok = false;
};

/// Everything the check found.
struct ControllerCheck {
  std::array<DofCheck, core::kDof> dof{};
  WrenchNoise wrench{};
  std::vector<ThrusterNoise> noise;  //!< rule 5 per thruster
  bool pass = false;                 //!< every verdict above holds
};

/// The allocator's weighted pseudo-inverse of the layout's B (firmware/core/allocation/
/// WeightedPseudoInverse.hpp) into `pinv`; returns its rank (6 when the layout is usable).
[[nodiscard]] int allocatorPseudoInverse(const core::ThrusterLayout& layout,
                                         const core::ThrusterVector& allocation_weights,
                                         core::PseudoInverse& pinv);

/// The output-layer integral factor of rule 1, (σ̄ − σ̂′z)ᵀσ̄ ≈ 1 + N_h/4 (every sigmoid near ½) [-].
[[nodiscard]] double integralFactor(int hidden_units);

/// The rules for gains `p` (S, Kv, Λ, F, filter cutoffs; N_h = hidden_units) on `vehicle`.
[[nodiscard]] ControllerCheck checkController(const core::NnControllerParams& p, int hidden_units,
                                              const VehicleLoop& vehicle);

}  // namespace auv::tune
