// TelemetryRecord.hpp — one telemetry row as plain data (trivially copyable, fixed size), the unit the 1 kHz
// loop hands to the writer thread through runtime::SpscRing: app::NodeTelemetry holds Eigen objects, which
// are not trivially copyable. OS-free and allocation-free: the loop thread calls select() and fromNode().
// Which rows are kept (TelemetryCsv.hpp): lock-step → answered samples whose NavState.Tick is a multiple of
// `every` (tick = NavState.Tick); free-running → every `every`-th iteration (tick = iteration − 1).
#pragma once

#include <array>
#include <cstdint>

#include "app/ControllerNode.hpp"

namespace auv::telemetry {

struct TelemetryRecord {
  std::uint64_t tick = 0U;                        //!< see the file comment
  std::uint8_t state = 0U;                        //!< SupervisorState wire value
  std::uint8_t readiness = 0U;                    //!< ThrusterReadiness wire value
  std::uint8_t saturated = 0U;                    //!< 1: an allocation limit was active
  std::uint32_t status_flags = 0U;                //!< ControllerStatus.FaultFlags
  std::array<double, 6> eta_m{};                  //!< measured η used [m, rad]
  std::array<double, 6> nu_m{};                   //!< measured ν used [m/s, rad/s]
  std::array<double, 6> eta_d{};                  //!< reference ηd [m, rad]
  std::array<double, 6> tau{};                    //!< requested wrench, body frame [N, N m]
  std::array<double, 6> tau_ach{};                //!< achieved wrench B·f [N, N m]
  std::array<double, core::kMaxThrusters> cmd{};  //!< commands sent after gating [−1, 1]
  double w_norm = 0.0;                            //!< ‖Ŵ‖_F
  double v_norm = 0.0;                            //!< ‖V̂‖_F

  /// The selection rule of the file comment. O(1).
  [[nodiscard]] static bool selects(const app::NodeTelemetry& t, std::uint32_t every, bool lock_step) {
    const std::uint32_t e = every == 0U ? 1U : every;
    if (lock_step) {
      return t.answered && t.nav_tick % e == 0U;
    }
    return t.iteration >= 1U && (t.iteration - 1U) % e == 0U;
  }

  /// Copy of the deterministic signals of one iteration; controller columns are 0 unless the law ran. O(1).
  [[nodiscard]] static TelemetryRecord fromNode(const app::NodeTelemetry& t, bool lock_step) {
    TelemetryRecord r;
    r.tick = lock_step ? static_cast<std::uint64_t>(t.nav_tick) : t.iteration - 1U;
    r.state = static_cast<std::uint8_t>(t.state);
    r.readiness = static_cast<std::uint8_t>(t.readiness);
    r.status_flags = t.status_flags;
    for (int i = 0; i < 6; ++i) {
      const auto k = static_cast<std::size_t>(i);
      r.eta_m[k] = t.measurement.eta[i];
      r.nu_m[k] = t.measurement.nu[i];
      if (t.stepped) {
        r.eta_d[k] = t.output.reference.eta_d[i];
        r.tau[k] = t.output.control.tau_body[i];
        r.tau_ach[k] = t.output.allocation.achieved[i];
      }
    }
    for (int i = 0; i < core::kMaxThrusters; ++i) {
      r.cmd[static_cast<std::size_t>(i)] = t.command[i];
    }
    if (t.stepped) {
      r.w_norm = t.output.control.w_norm;
      r.v_norm = t.output.control.v_norm;
      r.saturated = t.output.allocation.saturated ? 1U : 0U;
    }
    return r;
  }
};

}  // namespace auv::telemetry
