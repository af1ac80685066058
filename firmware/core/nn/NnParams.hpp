// NnParams.hpp — sizes and configuration of the two-layer NN controller (SPEC §2.1; Kuljača et al. §4-5;
// Lewis, Yesildirek & Liu 1996). Defaults are the paper's §5 values.
#pragma once

#include <cstdint>

#include "core/Types.hpp"

namespace auv::core {

inline constexpr int kNnInputs = 5 * kDof;  //!< x = [η̇dᵀ η̈dᵀ ηdᵀ η̇ᵀ ηᵀ]ᵀ, paper eq. (30)
inline constexpr int kNnHidden = 60;        //!< N_h, paper §5 ("N_w = 60")

using NnInputVector = Eigen::Matrix<Scalar, kNnInputs, 1>;
using NnInputBarVector = Eigen::Matrix<Scalar, kNnInputs + 1, 1>;   //!< x̄ = [1; x]
using NnHiddenVector = Eigen::Matrix<Scalar, kNnHidden, 1>;
using NnHiddenBarVector = Eigen::Matrix<Scalar, kNnHidden + 1, 1>;  //!< σ̄ = [1; σ]
using NnVMatrix = Eigen::Matrix<Scalar, kNnInputs + 1, kNnHidden>;  //!< V̂ 31×60
using NnWMatrix = Eigen::Matrix<Scalar, kNnHidden + 1, kDof>;       //!< Ŵ 61×6

enum class ControllerMode : std::uint8_t {
  kNn,  //!< PD + NN feed-forward + robustifying term, weights adapted online
  kPd,  //!< NN off: τ_η = Kv r only (same Kv, Λ) — the baseline
};

struct NnControllerParams {
  ControllerMode mode = ControllerMode::kNn;
  Vector6 kv = Vector6::Constant(220.0);     //!< diag(Kv), paper §5 [N s/m, N m s/rad]
  Vector6 lambda = Vector6::Constant(5.0);   //!< diag(Λ), paper §5 [1/s]
  Scalar f_gain = 545.0;                     //!< F = f·I (61×61), paper §5
  Scalar g_gain = 73.0;                      //!< G = g·I (31×31), paper §5
  Scalar kappa = 0.0005;                     //!< e-modification gain κ, paper §5 ("k")
  Scalar kz = 0.0;                           //!< robustifying gain Kz — not in the paper; see NnController.hpp
  Scalar z_bound = 0.0;                      //!< Z_B ≥ ‖Z‖_F of the ideal weights — not in the paper
  NnInputVector input_scale = NnInputVector::Ones();  //!< x_i ← input_scale_i · x_i before the net
  Scalar init_v_range = 0.0;                 //!< V̂(0) uniform in ±init_v_range (seeded)
  Scalar init_w_range = 0.0;                 //!< Ŵ(0) uniform in ±init_w_range (seeded)
  std::uint64_t seed = 1U;                   //!< PRNG seed for the weight initialisation
  Scalar weight_norm_limit = 0.0;            //!< ‖Ẑ‖_F projection radius; 0 = off
  Scalar dt_s = 0.001;                       //!< forward-Euler step of the tuning laws [s]
};

}  // namespace auv::core
