// GainDesign.hpp — proposes the NN trajectory controller's gains for a vehicle from its inertia, thrusters,
// slowest credible thruster lag and navigation noise, by the design rule of docs/nn-controller.md §11.5
// (the procedure, step by step, is docs/gain-design.md §2). Host tool code (auv_tune): pure functions, no
// I/O; std::vector/std::string are used freely.
//
// The procedure, for a crossover candidate ω_c (plant-referred, rad/s):
//   1. ω_c starts at the cap min(0.4/T, max_crossover) (rule 2: ω_c·T ≤ 0.4; for T → 0 the paper's
//      static-thruster K_P = 0.1·220 = 22 rad/s).
//   2. Λ = 0.25·ω_c (rule 2: Λ ≤ 0.3·ω_c), 2 significant digits.
//   3. ω_I = 0.2·ω_c (rules 2 and 4), F = ω_I·Kv/(1 + N_h/4) (rule 1), G = F·73/545 (the paper's ratio).
//   4. Kv = 220 /s (the paper's, so the controller's normalisation stays the paper's), K_P from
//      |L(jω_c)| = 1 (≈ ω_c), S_i = (K_P/Kv)·M_ii.
//   5. The values are rounded (3 significant digits) and the loop is evaluated with the rounded ones by
//      ControllerCheck.hpp (the same evaluation as auv_tune check): the crossover solved from |L| = 1, φ_m
//      for NN and PD, T_b(Λ + ω_I) < 1 and rule 5 per thruster.
//   6. If φ_m(NN) < the budget (45° unless stated), T_b(Λ + ω_I) ≥ 1 or a thruster fails rule 5, ω_c is
//      lowered by 1 % of the cap and everything from step 2 is redone; below min_crossover the design is
//      refused.
// With a measurement filter (filter_cutoff_rad_s > 0, firmware/core/MeasurementFilter.hpp on every state
// of η and ν) the loop carries its phase atan(ω/ω_f) and magnitude 1/√(1 + (ω/ω_f)²), T_b = T + 1/ω_f, and
// rule 5 sees the filtered noise (WrenchNoise.hpp, FilteredNoise.hpp; docs/gain-design.md §3).
// κ, Kz, Z_B, the input scaling, the anti-windup hold and the initialisation keep the paper's values
// (config/controller/npsauv_paper_normalised.toml): with Kv = 220 on the S-normalised plant their meaning is
// the paper's (docs/gain-design.md §2, step 7).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/Types.hpp"
#include "core/allocation/ThrusterParams.hpp"
#include "core/nn/NnParams.hpp"
#include "sim_host/tune/ControllerCheck.hpp"
#include "sim_host/tune/NavigationNoise.hpp"
#include "sim_host/tune/NoiseCheck.hpp"

namespace auv::tune {

/// The rule's numbers (docs/nn-controller.md §11.5), kept apart so a test can move one.
struct DesignRules {
  double max_lag_product = 0.4;        //!< ω_c·T ≤ 0.4 (rule 2) [-]
  double lambda_ratio = 0.25;          //!< Λ = 0.25·ω_c (rule 2 allows ≤ 0.3) [-]
  double integral_ratio = 0.2;         //!< ω_I = 0.2·ω_c (rules 2, 4: 1/ω_I ≥ 5/ω_c) [-]
  double min_phase_margin_deg = 45.0;  //!< rule 2's budget [deg] (auv_tune --min-phase-margin-deg)
  /// Cap for T → 0: the paper's gains on the normalised plant, K_P = 0.1·220 (docs/nn-controller.md §11.1,
  /// config/controller/npsauv_paper_normalised.toml) [rad/s].
  double max_crossover_rad_s = 22.0;
  /// Floor: below ≈ 1 rad/s the rigid-body loop model stops holding (restoring and damping act near
  /// 0.9 rad/s, docs/nn-controller.md §11.1) and the loop no longer outruns the reference filters
  /// (0.5–1 rad/s, config/trajectories/) [rad/s].
  double min_crossover_rad_s = 1.0;
  double crossover_step = 0.01;  //!< each retry lowers ω_c by this fraction of the cap [-]
};

/// Everything the design needs.
struct DesignInputs {
  core::Vector6 inertia = core::Vector6::Zero();  //!< M_ii, rigid body + added mass [kg ×3, kg m² ×3]
  core::ThrusterLayout layout{};                  //!< B, limits, rate limits
  core::ThrusterVector allocation_weights = core::ThrusterVector::Ones();  //!< W of the allocator [-]
  std::vector<std::string> thruster_names;                                 //!< for the report (optional)
  double dt_s = 0.001;  //!< control period = loop delay τ_d [s]
  double lag_s = 0.1;   //!< slowest credible thruster time constant T [s]
  NavigationNoise noise{};
  int hidden_units = core::kNnHidden;  //!< N_h [-]
  double filter_cutoff_rad_s =
      0.0;  //!< ω_f of the measurement filter on every η and ν state [rad/s]; 0 = none
  DesignRules rules{};
  /// κ of the e-modification; empty = the paper's 0.0005. Not part of the loop rule: the leakage acts on a
  /// time scale of ‖r‖-weighted hours, which only a soak shows (docs/gain-design.md §9).
  std::optional<double> kappa;
};

/// One limit that pushed ω_c below its cap, in words (e.g. "φ_m(NN) 42.6° < 45°").
struct Limitation {
  double omega_c_rad_s = 0.0;  //!< the candidate that failed [rad/s]
  std::string reason;
};

/// The proposal: the controller file's values and how they were reached.
struct GainDesign {
  core::NnControllerParams params{};  //!< every key of the controller file (mode nn)
  int hidden_units = core::kNnHidden;

  // The chain of §11.5, with the rounded values.
  double omega_c_cap_rad_s = 0.0;                 //!< step 1's cap [rad/s]
  std::string cap_reason;                         //!< "ω_c·T ≤ 0.4" or "static-thruster maximum"
  double omega_c_design_rad_s = 0.0;              //!< the candidate accepted [rad/s]
  double s_over_m = 0.0;                          //!< S_i/M_ii [-] (3 significant digits)
  double k_p_rad_s = 0.0;                         //!< (S/M)·Kv [rad/s]
  double omega_i_rad_s = 0.0;                     //!< F·(1 + N_h/4)/Kv [rad/s]
  double omega_c_nn_rad_s = 0.0;                  //!< |L(jω)| = 1 with the NN (worst DOF) [rad/s]
  double omega_c_pd_rad_s = 0.0;                  //!< the same for PD (ω_I = 0) [rad/s]
  double phase_margin_nn_deg = 0.0;               //!< worst DOF [deg]
  double phase_margin_pd_deg = 0.0;               //!< worst DOF [deg]
  double pd_margin_ceiling_deg = 0.0;             //!< asin((1 − ΛT)/(1 + ΛT)) [deg]
  double lag_bound = 0.0;                         //!< T_b·(Λ + ω_I) [-], must be < 1
  double bound_lag_s = 0.0;                       //!< T_b = T (+ 1/ω_f with the filter) [s]
  double lag_s = 0.0;                             //!< T used [s]
  double dt_s = 0.0;                              //!< τ_d used [s]
  double filter_cutoff_rad_s = 0.0;               //!< ω_f [rad/s]; 0 = no filter
  double filter_alpha = 1.0;                      //!< 1 − e^(−ω_f·dt) [-]; 1 = no filter
  double filter_phase_deg = 0.0;                  //!< atan(ω_c/ω_f) at the NN crossover (worst DOF) [deg]
  WrenchNoise wrench{};                           //!< σ_r, σ_τ and their tick changes per DOF
  core::Vector6 sigma_r = core::Vector6::Zero();  //!< √(σ̃_ν² + Λ²σ̃_η²), after the filter [m/s, rad/s]
  core::Vector6 sigma_tau = core::Vector6::Zero();  //!< S·Kv·σ_r [N, N m]
  std::vector<ThrusterNoise> noise;                 //!< rule 5 per thruster
  std::vector<Limitation> limitations;  //!< why ω_c is below the cap (first failure of each kind)
};

enum class DesignStatus : std::uint8_t {
  kOk,            //!< design holds every rule
  kBadInput,      //!< inputs out of range (message says which)
  kNoSafeDesign,  //!< no ω_c ≥ min_crossover meets the rules (message says which rule failed last)
};

struct DesignOutcome {
  DesignStatus status = DesignStatus::kBadInput;
  std::optional<GainDesign> design;  //!< set only for kOk
  std::string message;               //!< empty for kOk
};

/// The paper's values the design keeps (Kuljača et al. §5; config/controller/npsauv_paper_normalised.toml).
inline constexpr double kPaperKv_per_s = 220.0;
inline constexpr double kPaperF = 545.0;
inline constexpr double kPaperG = 73.0;

/// The procedure above. Deterministic: the same inputs give the same bits. O(steps · kDof) with at most
/// 1/crossover_step candidates.
[[nodiscard]] DesignOutcome designGains(const DesignInputs& in);

}  // namespace auv::tune
