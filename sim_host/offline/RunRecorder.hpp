// RunRecorder.hpp — what one closed-loop run leaves behind: a CSV of every signal (decimated to the
// scenario's csv_period_s, shortest round-trip decimals, so two runs compare byte for byte) and the metrics
// of the paper comparison: RMS and max tracking error per DOF after the transient, control effort, time in
// saturation, weight norms — plus the first-half/second-half split used to show that nothing drifts.
#pragma once

#include <array>
#include <cstdio>
#include <string>

#include "core/ControlCore.hpp"
#include "telemetry/CsvLine.hpp"

namespace auv::sim {

struct RunMetrics {
  std::array<double, 6> rms{};         //!< RMS of ηd − η after the transient [m, rad]
  std::array<double, 6> max_abs{};     //!< max |ηd − η| after the transient [m, rad]
  std::array<double, 6> rms_first{};   //!< RMS over the first half of the post-transient window
  std::array<double, 6> rms_second{};  //!< RMS over the second half
  double effort_rms_n = 0.0;         //!< RMS over time of ‖f‖₂ (all thrusters) after the transient [N]
  double saturation_fraction = 0.0;  //!< share of post-transient ticks with an active allocation limit
  double w_norm_end = 0.0;           //!< ‖Ŵ‖_F at the end
  double v_norm_end = 0.0;           //!< ‖V̂‖_F at the end
  double z_norm_max_first = 0.0;     //!< max ‖Ẑ‖_F over the first half of the window
  double z_norm_max_second = 0.0;    //!< max ‖Ẑ‖_F over the second half
  double max_abs_tau = 0.0;          //!< max |τ_i| requested, any DOF [N or N m] (boundedness)
  std::uint64_t fault_ticks = 0U;    //!< ticks in the safe state
  std::uint64_t samples = 0U;        //!< post-transient ticks
};

class RunRecorder {
 public:
  /// csv_path empty → no CSV. Window halves split at (transient + duration)/2.
  RunRecorder(const std::string& csv_path, int thruster_count, double dt_s, double transient_s,
              double duration_s, double csv_period_s);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  [[nodiscard]] bool ok() const { return csv_path_.empty() || file_ != nullptr; }

  /// One tick: the controller's output and the plant's true state after the control was applied.
  void add(std::uint64_t tick, const core::CoreOutput& ctrl, const core::Vector6& eta,
           const core::Vector6& nu, const core::ThrusterVector& thrust_n);

  /// Close the CSV and return the metrics.
  RunMetrics finish();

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
  std::uint64_t first_ = 0U, second_ = 0U;
  double effort_sum_sq_ = 0.0;
  std::uint64_t saturated_ = 0U;
  RunMetrics m_{};
  telemetry::CsvLine line_{};
};

}  // namespace auv::sim
