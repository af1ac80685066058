// PlantCsv.hpp — the simulator's side of a run as CSV: the plant's true state, the thrust the ESC models
// produce and the command they were given, one row per tick k with k % every == 0. Written by auv_offline
// (<c>_plant.csv) and by auv_sim with the same code, so a lock-step HIL run and the offline run of the same
// scenario can be compared byte for byte (shortest round-trip decimals via std::to_chars, as RunRecorder).
//
// Columns: tick,t_s,eta_{x,y,z,phi,theta,psi},nu_{u,v,w,p,q,r},thrust_0..n-1,cmd_0..n-1
//   row k is written after tick k was integrated: t_s = (k + 1)·dt is the time of the state, η [m, rad]
//   and ν [m/s, rad/s] are the true (noise-free) state at t_s, thrust_i [N] the ESC output at t_s and
//   cmd_i [-1, 1] the command applied during tick k (decoded from the bus; zero for Standby).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/Types.hpp"
#include "telemetry/CsvLine.hpp"

namespace auv::sim {

class PlantCsv {
 public:
  /// path empty → writes nothing (ok() stays true). every ≥ 1 (0 is taken as 1).
  PlantCsv(const std::string& path, int thruster_count, double dt_s, std::uint32_t every);
  ~PlantCsv();
  PlantCsv(const PlantCsv&) = delete;
  PlantCsv& operator=(const PlantCsv&) = delete;

  /// False when the file could not be opened or a write failed.
  [[nodiscard]] bool ok() const { return !failed_; }

  /// Tick k after it was integrated (see the file comment). Writes a row when k % every == 0. O(n).
  void add(std::uint64_t tick, const core::Vector6& eta, const core::Vector6& nu,
           const core::ThrusterVector& thrust_n, const core::ThrusterVector& command);

  /// Flush and close; returns ok(). Idempotent.
  bool close();

  [[nodiscard]] std::uint64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  int n_;
  double dt_s_;
  std::uint64_t every_;
  bool failed_ = false;
  std::uint64_t rows_ = 0U;
  telemetry::CsvLine line_{};
};

}  // namespace auv::sim
