// TelemetryWriter.hpp — the non-real-time side of telemetry (docs/architecture.md §6): a normal-priority
// thread that drains the loop's lock-free ring every 10 ms and writes the rows to the telemetry CSV. The loop
// never waits for it; if it falls behind, the ring refuses rows and the loop counts them.
#pragma once

#include <pthread.h>

#include <atomic>
#include <string>

#include "runtime/FirmwareLoop.hpp"
#include "telemetry/TelemetryCsv.hpp"

namespace auv::runtime {

class TelemetryWriter {
 public:
  /// Opens the CSV (check ok()); the thread starts with start().
  TelemetryWriter(TelemetryRing& ring, const std::string& path, int thruster_count, double dt_s,
                  std::uint32_t every, bool lock_step);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  [[nodiscard]] bool ok() const { return csv_.ok(); }
  /// Starts the writer thread (normal priority, 256 KiB stack: little to lock under mlockall). False if the
  /// thread could not be created.
  [[nodiscard]] bool start();
  /// Drains what is left, closes the file and joins. Returns false on a write error.
  bool finish();
  [[nodiscard]] std::uint64_t rows() const { return csv_.rows(); }

 private:
  void drain();
  void run();
  static void* entry(void* self);

  TelemetryRing* ring_;
  telemetry::TelemetryCsv csv_;
  std::atomic<bool> done_{false};
  bool started_ = false;
  pthread_t thread_{};
};

}  // namespace auv::runtime
