// NpsAuvTypes.hpp — the vocabulary shared by the NPS AUV II plant forms (17-state MSS form, 12-state
// wrench form) and their tools/tests: state/input vectors, the ocean current, the model variant.
#pragma once

#include <cstdint>

#include "core/Types.hpp"

namespace auv::sim {

using core::Scalar;

/// x = [u v w p q r | xN yE zD | φ θ ψ | δr δs δbp δbs n] ([m/s], [rad/s], [m], [rad], [rad], [rpm]).
using State17 = Eigen::Matrix<Scalar, 17, 1>;
/// ui = [δr_c δs_c δbp_c δbs_c n_c] ([rad] ×4, [rpm]).
using Input5 = Eigen::Matrix<Scalar, 5, 1>;

/// Ocean current as MSS npsauv.m takes it: horizontal speed/direction in NED and a heave component that
/// is applied directly in BODY z (roll/pitch ignored, docs/nps-auv-model.md §1 and §6 item 4).
struct NpsCurrent {
  Scalar speed_mps{0.0};      //!< [m/s] Vc
  Scalar direction_rad{0.0};  //!< [rad] βVc, NED direction the current flows towards
  Scalar heave_mps{0.0};      //!< [m/s] w_c, body z
};

/// Which NPS AUV II equations to use (docs/nps-auv-model.md §6).
enum class NpsVariant : std::uint8_t {
  kMss,        //!< Exactly MSS npsauv.m @736a3d1, quirks included (Z_h and M_h signs, Cm, u_r² drag).
  kCorrected,  //!< Z_h rigid-body sign and M_h gyroscopic sign fixed; Cm quirk fixed unless disabled.
};

/// Model options. `fix_crossflow_pitch` only matters for kCorrected (kMss is always as coded).
struct NpsAuvConfig {
  NpsVariant variant{NpsVariant::kMss};
  /// kCorrected: pitch cross-flow moment as the moment of the heave strip force, +ρ/2 Σ dxL·D·w_l·xL/Ucf
  /// with w_l = w_r − xL·q, instead of MSS's −ρ/2 Σ dxL·D·(w_r + xL·q)·xL/Ucf. Default on: the
  /// corrected model's heave force and pitch moment then come from one strip load (both forms agree for
  /// pure w or pure q and differ only in the w–q cross-coupling; docs/nps-auv-model.md §5.4, §6 item 3).
  bool fix_crossflow_pitch{true};
};

}  // namespace auv::sim
