// RunRecorder.hpp — what one closed-loop run leaves behind: a CSV of every signal (decimated to the
// scenario's csv_period_s, shortest round-trip decimals, so two runs compare byte for byte) and the metrics
// of the paper comparison: RMS and max tracking error per DOF after the transient, control effort, time in
// saturation, weight norms — plus the first-half/second-half split used to show that nothing drifts.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "core/ControlCore.hpp"
#include "core/allocation/ThrusterParams.hpp"
#include "telemetry/CsvLine.hpp"

namespace auv::sim {

/// One window of a long run (RunRecorder::setWindow): what a soak compares hour by hour.
struct WindowMetrics {
  double t_start_s = 0.0;           //!< window start [s]
  double t_end_s = 0.0;             //!< last tick recorded in it [s]
  std::array<double, 6> rms{};      //!< RMS of ηd − η [m, rad]
  std::array<double, 6> rms_nav{};  //!< RMS of ηd − η̃ [m, rad]
  double z_norm_max = 0.0;          //!< max ‖Ẑ‖_F
  double max_abs_tau = 0.0;         //!< max |τ_i| [N, N m]
  double thrust_limit_fraction = 0.0;
  double rate_limit_fraction = 0.0;
  std::uint64_t nonfinite = 0U;  //!< ticks with a non-finite error, τ or weight norm
  std::uint64_t samples = 0U;
  long rss_kib = 0;  //!< the process's resident set at the window's end [KiB] (0: unknown)
};

struct RunMetrics {
  std::array<double, 6> rms{};         //!< RMS of ηd − η after the transient [m, rad]
  std::array<double, 6> max_abs{};     //!< max |ηd − η| after the transient [m, rad]
  std::array<double, 6> rms_first{};   //!< RMS over the first half of the post-transient window
  std::array<double, 6> rms_second{};  //!< RMS over the second half
  /// RMS of ηd − η̃ after the transient, η̃ the navigation solution the controller received [m, rad]: the
  /// part of the tracking error the controller is responsible for. The error against the true state
  /// (`rms`) adds the navigation error, which no feedback can remove and which is the same sequence for
  /// every controller of a scenario (docs/simulator.md §4).
  std::array<double, 6> rms_nav{};
  std::array<double, 6> rms_nav_first{};   //!< the same over the first half of the window
  std::array<double, 6> rms_nav_second{};  //!< the same over the second half
  double effort_rms_n = 0.0;         //!< RMS over time of ‖f‖₂ (all thrusters) after the transient [N]
  double saturation_fraction = 0.0;  //!< share of post-transient ticks with an active allocation limit
  /// Share of post-transient ticks on which some thruster's commanded thrust sits at its thrust limit
  /// (within 10⁻⁶ of its range of the curve's maximum forward or reverse thrust).
  double thrust_limit_fraction = 0.0;
  /// Share of post-transient ticks on which some thruster's commanded thrust moved by its whole rate window
  /// (rate limit × dt, within 10⁻⁶ of it) since the tick before. The two are reported apart because they
  /// mean different things: a thrust limit is the vehicle's authority, a rate limit is chatter or a step.
  double rate_limit_fraction = 0.0;
  /// RMS over post-transient ticks and thrusters of the commanded thrust's rate of change (f_k − f_{k−1})/dt
  /// [N/s]: what the ESCs and the batteries see of command chatter.
  double thrust_rate_rms_n_per_s = 0.0;
  double w_norm_end = 0.0;             //!< ‖Ŵ‖_F at the end
  double v_norm_end = 0.0;             //!< ‖V̂‖_F at the end
  double z_norm_max_first = 0.0;       //!< max ‖Ẑ‖_F over the first half of the window
  double z_norm_max_second = 0.0;      //!< max ‖Ẑ‖_F over the second half
  double max_abs_tau = 0.0;            //!< max |τ_i| requested, any DOF [N or N m] (boundedness)
  std::uint64_t fault_ticks = 0U;      //!< ticks in the safe state
  std::uint64_t samples = 0U;          //!< post-transient ticks
  std::vector<WindowMetrics> windows;  //!< per window of RunRecorder::setWindow (empty: off)
};

class RunRecorder {
 public:
  /// csv_path empty → no CSV. Window halves split at (transient + duration)/2. `thrusters` is the
  /// controller's view of the thrusters (its limits classify the commanded thrust, as the allocator has
  /// them).
  RunRecorder(const std::string& csv_path, const core::ThrusterLayout& thrusters, double dt_s,
              double transient_s, double duration_s, double csv_period_s);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  [[nodiscard]] bool ok() const { return csv_path_.empty() || file_ != nullptr; }

  /// One tick: the controller's output, the plant's true state after the control was applied, and the
  /// navigation solution η̃ the controller stepped on (ηd − η̃: RunMetrics::rms_nav).
  void add(std::uint64_t tick, const core::CoreOutput& ctrl, const core::Vector6& eta,
           const core::Vector6& nu, const core::ThrusterVector& thrust_n, const core::Vector6& eta_nav);

  /// Also keep metrics per window of window_s [s] after the transient (a soak's hour by hour); ≤ 0 = off.
  /// Windows are reserved here, so add() does not allocate.
  void setWindow(double window_s, double duration_s);

  /// Close the CSV and return the metrics.
  RunMetrics finish();

  /// Resident set size of this process [KiB] from /proc/self/statm; 0 where it cannot be read.
  [[nodiscard]] static long residentKib();

 private:
  void writeHeader();
  void writeRow(std::uint64_t tick, const core::CoreOutput& ctrl, const core::Vector6& eta,
                const core::Vector6& nu, const core::Vector6& err, const core::ThrusterVector& thrust_n);

  std::string csv_path_;
  std::FILE* file_ = nullptr;
  int n_;
  double dt_s_;
  double transient_s_;
  double split_s_;
  std::uint64_t csv_every_;
  std::array<double, 6> sum_sq_{}, sum_sq_first_{}, sum_sq_second_{};
  std::array<double, 6> nav_sq_{}, nav_sq_first_{}, nav_sq_second_{};
  std::uint64_t first_ = 0U, second_ = 0U;
  double effort_sum_sq_ = 0.0;
  std::uint64_t saturated_ = 0U;
  std::uint64_t at_thrust_limit_ = 0U;
  std::uint64_t at_rate_limit_ = 0U;
  double thrust_rate_sum_sq_ = 0.0;  //!< Σ over ticks and thrusters of ((f_k − f_{k−1})/dt)² [N²/s²]
  core::ThrusterVector min_n_ = core::ThrusterVector::Zero();   //!< reverse limit along direction [N]
  core::ThrusterVector max_n_ = core::ThrusterVector::Zero();   //!< forward limit [N]
  core::ThrusterVector step_n_ = core::ThrusterVector::Zero();  //!< rate window per tick [N], 0 = none
  core::ThrusterVector prev_n_ = core::ThrusterVector::Zero();  //!< commanded thrust of the tick before [N]
  void addToWindow(double t, const core::CoreOutput& ctrl, const core::Vector6& err,
                   const core::Vector6& err_nav, bool at_thrust, bool at_rate);
  void closeWindow();

  RunMetrics m_{};
  telemetry::CsvLine line_{};
  double window_s_ = 0.0;  //!< 0 = no windows
  WindowMetrics win_{};    //!< the open window (sums in rms/rms_nav until closeWindow)
  std::uint64_t win_thrust_ = 0U;
  std::uint64_t win_rate_ = 0U;
};

}  // namespace auv::sim
