// TelemetryWriter.cpp — see TelemetryWriter.hpp.
#include "runtime/TelemetryWriter.hpp"

#include <chrono>
#include <thread>

#include "hal/linux/RealtimeSetup.hpp"

namespace auv::runtime {

TelemetryWriter::TelemetryWriter(TelemetryRing& ring, const std::string& path, int thruster_count,
                                 double dt_s, std::uint32_t every, bool lock_step)
    : ring_(&ring), csv_(path, thruster_count, dt_s, every, lock_step) {}

TelemetryWriter::~TelemetryWriter() {
  static_cast<void>(finish());
}

void TelemetryWriter::drain() {
  telemetry::TelemetryRecord r;
  while (ring_->tryPop(r)) {
    csv_.write(r);
  }
}

void TelemetryWriter::run() {
  while (!done_.load(std::memory_order_acquire)) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  drain();
}

void* TelemetryWriter::entry(void* self) {
  static_cast<TelemetryWriter*>(self)->run();
  return nullptr;
}

bool TelemetryWriter::start() {
  hal::linux_backend::RealtimeThreadOptions normal;
  normal.fifo_priority = 0;
  normal.cpu = -1;
  normal.stack_bytes = std::size_t{256} * 1024U;  // [byte] fopen/fwrite/to_chars need a few kB
  const hal::linux_backend::RealtimeThreadStart t =
      hal::linux_backend::RealtimeSetup::startThread(normal, entry, this);
  started_ = t.started;
  thread_ = t.thread;
  return started_;
}

bool TelemetryWriter::finish() {
  done_.store(true, std::memory_order_release);
  if (started_) {
    static_cast<void>(hal::linux_backend::RealtimeSetup::joinThread(thread_));
    started_ = false;
  }
  drain();
  return csv_.close();
}

}  // namespace auv::runtime
