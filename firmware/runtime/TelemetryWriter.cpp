// TelemetryWriter.cpp — see TelemetryWriter.hpp.
#include "runtime/TelemetryWriter.hpp"

#include <chrono>

namespace auv::runtime {

TelemetryWriter::TelemetryWriter(TelemetryRing& ring, const std::string& path, int thruster_count, double dt_s,
                                 std::uint32_t every, bool lock_step)
    : ring_(&ring), csv_(path, thruster_count, dt_s, every, lock_step) {}

TelemetryWriter::~TelemetryWriter() { static_cast<void>(finish()); }

void TelemetryWriter::drain() {
  telemetry::TelemetryRecord r;
  while (ring_->tryPop(r)) {
    csv_.write(r);
  }
}

void TelemetryWriter::start() {
  thread_ = std::thread([this] {
    while (!done_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    drain();
  });
}

bool TelemetryWriter::finish() {
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) {
    thread_.join();
  }
  drain();
  return csv_.close();
}

}  // namespace auv::runtime
