// TelemetryCsv.hpp — the firmware's telemetry file: one CSV row per selected controller-node iteration
// (app::NodeTelemetry), written by auv_fw's non-real-time writer thread and by auv_offline with the same
// rule and the same number formatting (shortest round-trip decimals, std::to_chars), so a lock-step HIL run
// and an offline run of one scenario give byte-identical files. Only deterministic signals are written (no
// wall-clock times, no iteration counts, which depend on how the OS scheduled the loop).
//
// Columns: tick,t_s,state,readiness,status_flags,eta_m_{x,y,z,phi,theta,psi},nu_m_{u,v,w,p,q,r},
// eta_d_{…},tau_0..5,tau_ach_0..5,cmd_0..n−1,w_norm,v_norm,saturated — the measurement used [m, rad, m/s,
// rad/s], the reference, the requested and achieved wrench [N, N m], the commands sent after gating [−1, 1],
// ‖Ŵ‖_F, ‖V̂‖_F and 1 when an allocation limit was active. Controller columns are 0 when the law did not run.
// Selection: lock-step → rows for answered samples whose NavState.Tick is a multiple of `every` (tick =
// NavState.Tick); free-running → every `every`-th iteration (tick = iteration − 1).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "app/ControllerNode.hpp"
#include "telemetry/CsvLine.hpp"
#include "telemetry/TelemetryRecord.hpp"

namespace auv::telemetry {

class TelemetryCsv {
 public:
  /// Opens path for writing (check ok()). every ≥ 1.
  TelemetryCsv(const std::string& path, int thruster_count, double dt_s, std::uint32_t every, bool lock_step);
  ~TelemetryCsv();
  TelemetryCsv(const TelemetryCsv&) = delete;
  TelemetryCsv& operator=(const TelemetryCsv&) = delete;

  [[nodiscard]] bool ok() const { return file_ != nullptr; }
  /// Writes the row if TelemetryRecord::selects() keeps it (offline: called every tick). Returns whether it
  /// did.
  bool add(const app::NodeTelemetry& t);
  /// Writes one row already selected (auv_fw's writer thread, from the ring).
  void write(const TelemetryRecord& r);
  /// Flush and close (also done by the destructor). Returns false on a write error.
  bool close();
  [[nodiscard]] std::uint64_t rows() const { return rows_; }

 private:
  std::FILE* file_ = nullptr;
  int n_;
  double dt_s_;
  std::uint32_t every_;
  bool lock_step_;
  bool write_error_ = false;
  std::uint64_t rows_ = 0U;
  CsvLine line_{};
};

}  // namespace auv::telemetry
