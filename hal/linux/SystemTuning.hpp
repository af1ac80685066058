// SystemTuning.hpp — the process-wide real-time settings of docs/realtime-and-can.md §2 beyond the loop
// thread itself, each reporting instead of failing (the caller prints one warning line per step that did not
// take):
//   - /dev/cpu_dma_latency held at 0 µs for the life of the process (keeps the CPUs out of deep C-states,
//     whose exit latency is tens to hundreds of µs; the kernel honours it while the file stays open);
//   - RT throttling: kernel.sched_rt_runtime_us other than −1 lets the kernel stop SCHED_FIFO tasks for the
//     rest of each second after 950 ms of run time — reported, not changed (a system-wide setting).
#pragma once

#include <array>

namespace auv::hal::linux_backend {

class CpuDmaLatency {
 public:
  CpuDmaLatency() = default;
  ~CpuDmaLatency();
  CpuDmaLatency(const CpuDmaLatency&) = delete;
  CpuDmaLatency& operator=(const CpuDmaLatency&) = delete;

  /// Opens /dev/cpu_dma_latency and writes 0; false (with why()) when not permitted or not there.
  [[nodiscard]] bool hold();
  [[nodiscard]] const char* why() const { return why_.data(); }

 private:
  int fd_ = -1;
  std::array<char, 160> why_{};
};

/// Empty when RT throttling is off (sched_rt_runtime_us = −1); otherwise a one-line explanation.
[[nodiscard]] std::array<char, 200> rtThrottlingWarning();

}  // namespace auv::hal::linux_backend
