// SystemTuning.cpp — see SystemTuning.hpp.
#include "hal/linux/SystemTuning.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace auv::hal::linux_backend {

CpuDmaLatency::~CpuDmaLatency() {
  if (fd_ >= 0) {
    static_cast<void>(::close(fd_));  // releases the latency request
  }
}

bool CpuDmaLatency::hold() {
  fd_ = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    static_cast<void>(std::snprintf(why_.data(), why_.size(),
                                    "/dev/cpu_dma_latency: %s (CPU idle states stay enabled)",
                                    std::generic_category().message(err).c_str()));
    return false;
  }
  const std::int32_t zero_us = 0;  // [µs] the kernel's PM QoS takes a binary s32
  if (::write(fd_, &zero_us, sizeof(zero_us)) != static_cast<ssize_t>(sizeof(zero_us))) {
    const int err = errno;
    static_cast<void>(std::snprintf(why_.data(), why_.size(), "/dev/cpu_dma_latency: write: %s",
                                    std::generic_category().message(err).c_str()));
    static_cast<void>(::close(fd_));
    fd_ = -1;
    return false;
  }
  return true;
}

std::array<char, 200> rtThrottlingWarning() {
  std::array<char, 200> out{};
  std::FILE* f = std::fopen("/proc/sys/kernel/sched_rt_runtime_us", "r");
  if (f == nullptr) {
    return out;
  }
  long runtime_us = -1;
  const int n = std::fscanf(f, "%ld", &runtime_us);
  static_cast<void>(std::fclose(f));
  if (n == 1 && runtime_us >= 0) {
    static_cast<void>(std::snprintf(
        out.data(), out.size(),
        "RT throttling is on (kernel.sched_rt_runtime_us = %ld): SCHED_FIFO may be stopped for the rest "
        "of a second; set it to -1 on the vehicle computer",
        runtime_us));
  }
  return out;
}

}  // namespace auv::hal::linux_backend
