// PlantModel.hpp — the one shape the closed loop needs from a 6-DOF vehicle model driven by a body wrench:
// ν̇ = f(η, ν, τ, current), affine in τ with slope M⁻¹, and η̇ = J(η)ν. Adapters for the NPS AUV II (paper
// vehicle, wrench form) and the BlueROV2 Heavy live behind it, so the loop, the computed-torque law and
// the metrics are written once.
#pragma once

#include <memory>

#include "core/Types.hpp"
#include "sim_host/plant/NpsAuvTypes.hpp"
#include "sim_host/plant/PlantMismatch.hpp"
#include "sim_host/plant/PlantState.hpp"

namespace auv::sim {

using core::Matrix6;
using core::Vector3;
using core::Vector6;

enum class VehicleKind : std::uint8_t { kNpsAuv, kBlueRov2Heavy };

/// Ocean current as the plant sees it at one instant (both forms, from sim_host/env/OceanCurrent).
struct CurrentSample {
  Vector3 ned_m_s = Vector3::Zero();  //!< [m/s] NED
  NpsCurrent mss{};                   //!< the same current in npsauv.m's (Vc, βVc, w_c) form
};

class PlantModel {
 public:
  PlantModel() = default;
  PlantModel(const PlantModel&) = delete;
  PlantModel& operator=(const PlantModel&) = delete;
  virtual ~PlantModel() = default;

  [[nodiscard]] virtual const Matrix6& massMatrix() const = 0;
  /// ν̇ [m/s², rad/s²] for pose η, absolute body velocity ν, body wrench τ at CO [N, N m]. O(1).
  [[nodiscard]] virtual Vector6 nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                                      const CurrentSample& current) const = 0;
  /// η̇ = J(η)ν. O(1).
  [[nodiscard]] virtual Vector6 etaDot(const Vector6& eta, const Vector6& nu) const = 0;
  /// [η̇; ν̇] at x = [η; ν]: the same bits as [etaDot(η, ν); nuDot(η, ν, τ, current)], in one call, the RK4
  /// stage of the simulator. The vehicles' overrides evaluate what both halves need (the attitude's sines
  /// and cosines) once. O(1).
  [[nodiscard]] virtual State12 derivative(const State12& x, const Vector6& tau,
                                           const CurrentSample& current) const;
};

/// NPS AUV II wrench form (docs/nps-auv-model.md §7). `corrected` selects the variant; `mismatch` (default:
/// none, the nominal model) perturbs it (PlantMismatch.hpp, docs/campaign.md §2).
[[nodiscard]] std::unique_ptr<PlantModel> makeNpsAuvPlant(NpsVariant variant,
                                                          const PlantMismatch& mismatch = {});
/// BlueROV2 Heavy with von Benzon et al. 2022 parameters, perturbed by `mismatch`
/// (BlueRov2HeavyMismatch.hpp).
[[nodiscard]] std::unique_ptr<PlantModel> makeBlueRov2HeavyPlant(const PlantMismatch& mismatch = {});
/// Either vehicle (`variant` for the NPS AUV only).
[[nodiscard]] std::unique_ptr<PlantModel> makePlant(VehicleKind vehicle, NpsVariant variant,
                                                    const PlantMismatch& mismatch = {});

}  // namespace auv::sim
