// CampaignDraw.hpp — one Monte-Carlo draw of the plant-side mismatch (docs/campaign.md §2): what is drawn
// (DrawSpread, every range configurable), the drawn values (Draw), and the scenario they make
// (applyDraw). The controllers keep the scenario's nominal files; only the simulated plant, its thrusters,
// the water and the start pose change.
#pragma once

#include <array>
#include <cstdint>

#include "core/Types.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/plant/PlantMismatch.hpp"

namespace auv::sim::campaign {

/// The ranges of a campaign. Every value is drawn uniformly (docs/campaign.md §2 gives the sources).
struct DrawSpread {
  double mass = 0.25;         //!< mass, I_x, I_y, I_z, added mass, damping: factor in [1 − s, 1 + s] [-]
  double cg_xy_m = 0.03;      //!< x_G, y_G offset in [−c, c] [m]
  double zg = 0.30;           //!< vertical CG–CB distance: factor in [1 − z, 1 + z] [-]
  double tau_lo = 0.5;        //!< thruster time constant: the scenario's × [lo, hi] [-]
  double tau_hi = 1.5;        //!< (0.1 s → 0.05 … 0.15 s)
  double thrust_gain = 0.10;  //!< per-thruster thrust gain in [1 − g, 1 + g] [-]
  double fault_probability = 0.5;         //!< chance that one thruster fails [-]
  double current_max_m_s = 0.3;           //!< current speed in [0, max] [m/s], direction in [0, 2π)
  double pose_m = 0.5;                    //!< start x, y, z offset each in [−p, p] [m]
  double yaw_rad = 0.087266462599716477;  //!< start yaw offset in [−ψ, ψ] [rad] (5°)
};

/// The values of one draw, in the order they are taken from the draw's CampaignRng (docs/campaign.md §3).
/// Every value is drawn whatever the others are, so changing one range never shifts another value.
struct Draw {
  std::uint64_t index = 0U;  //!< K
  std::uint64_t seed = 0U;   //!< SEED
  PlantMismatch mismatch{};
  core::ThrusterVector thrust_gain = core::ThrusterVector::Ones();  //!< first thruster_count used
  int thruster_count = 0;
  double thruster_tau_s = 0.0;  //!< [s]
  int fault_thruster = -1;      //!< −1: no failure drawn (the scenario's own [esc_fault], if any, stays)
  double fault_at_s = 0.0;      //!< [s]
  double current_speed_m_s = 0.0;
  double current_direction_rad = 0.0;
  std::uint64_t current_seed = 0U;
  std::uint64_t noise_seed = 0U;
  std::uint64_t drift_seed = 0U;
  std::array<double, 3> pose_offset_m{};  //!< added to initial x, y, z [m]
  double yaw_offset_rad = 0.0;            //!< added to initial ψ [rad]
};

/// Draw K of the campaign with seed SEED on `scenario` (its thruster count, time constant, duration and
/// transient set the ranges). The same arguments give the same draw on every machine. O(thrusters).
[[nodiscard]] Draw makeDraw(const Scenario& scenario, const DrawSpread& spread, std::uint64_t seed,
                            std::uint64_t draw);

/// `scenario` as the draw makes it: [mismatch], thruster time constant, a failing thruster (if drawn),
/// the current's mean speed and direction (a constant current when the scenario has none; a Gauss–Markov
/// one keeps its process with its bounds widened to hold the mean) and seed, the noise and drift seeds,
/// and the start pose. O(1).
[[nodiscard]] Scenario applyDraw(const Scenario& scenario, const Draw& draw);

}  // namespace auv::sim::campaign
