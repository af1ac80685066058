// RealtimeSetupTest.cpp — each real-time step either takes effect (checked from inside the thread, not
// from the return value alone) or says why not; the thread always starts. Runs on the host directly:
// whether SCHED_FIFO and mlockall are permitted here is exactly what the degraded path is for.
#include "hal/linux/RealtimeSetup.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace auv::hal::linux_backend {
namespace {

struct Observed {
  int policy = -1;
  int priority = -1;
  bool pinned_only_to_cpu = false;
  int cpu = -1;
};

void* observe(void* arg) {
  auto* seen = static_cast<Observed*>(arg);
  sched_param param{};
  static_cast<void>(pthread_getschedparam(pthread_self(), &seen->policy, &param));
  seen->priority = param.sched_priority;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof(set), &set) == 0 && CPU_COUNT(&set) == 1) {
    seen->pinned_only_to_cpu = true;
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(static_cast<std::size_t>(c), &set)) {
        seen->cpu = c;
      }
    }
  }
  return arg;
}

int firstAllowedCpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) {
    return 0;
  }
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(static_cast<std::size_t>(c), &set)) {
      return c;
    }
  }
  return 0;
}

TEST(RealtimeSetup, FifoThreadRunsAtTheRequestedPriorityOrSaysWhyNot) {
  RealtimeThreadOptions options;
  options.fifo_priority = 10;
  options.cpu = firstAllowedCpu();
  options.stack_bytes = 256U * 1024U;
  Observed seen;
  const RealtimeThreadStart start = RealtimeSetup::startThread(options, observe, &seen);
  ASSERT_TRUE(start.started) << start.creation.text();
  void* result = nullptr;
  ASSERT_TRUE(RealtimeSetup::joinThread(start.thread, &result).ok);
  EXPECT_EQ(result, &seen);

  if (start.scheduling.ok) {
    EXPECT_EQ(seen.policy, SCHED_FIFO) << "reported FIFO but the thread runs with policy " << seen.policy;
    EXPECT_EQ(seen.priority, 10);
    EXPECT_STREQ(start.scheduling.text(), "");
  } else {
    std::printf("degraded as designed: %s\n", start.scheduling.text());
    EXPECT_EQ(seen.policy, SCHED_OTHER);
    EXPECT_EQ(start.scheduling.sys_errno, EPERM);
    EXPECT_NE(std::strstr(start.scheduling.text(), "SCHED_FIFO"), nullptr) << start.scheduling.text();
  }
  if (start.affinity.ok) {
    EXPECT_TRUE(seen.pinned_only_to_cpu);
    EXPECT_EQ(seen.cpu, options.cpu);
  } else {
    std::printf("affinity degraded: %s\n", start.affinity.text());
    EXPECT_NE(start.affinity.text()[0], '\0');
  }
}

TEST(RealtimeSetup, UnusableSettingsDegradeWithAMessage) {
  RealtimeThreadOptions options;
  options.fifo_priority = 1000;   // outside 1..99
  options.cpu = CPU_SETSIZE + 5;  // no such CPU
  Observed seen;
  const RealtimeThreadStart start = RealtimeSetup::startThread(options, observe, &seen);
  ASSERT_TRUE(start.started) << "the loop must still run, unprivileged";
  ASSERT_TRUE(RealtimeSetup::joinThread(start.thread).ok);
  EXPECT_FALSE(start.scheduling.ok);
  EXPECT_FALSE(start.affinity.ok);
  EXPECT_NE(std::strstr(start.scheduling.text(), "1000"), nullptr) << start.scheduling.text();
  EXPECT_NE(std::strstr(start.affinity.text(), "CPU"), nullptr) << start.affinity.text();
  EXPECT_NE(seen.policy, SCHED_FIFO);
}

TEST(RealtimeSetup, NoFifoRequestedMeansNormalPriority) {
  RealtimeThreadOptions options;
  options.fifo_priority = 0;
  Observed seen;
  const RealtimeThreadStart start = RealtimeSetup::startThread(options, observe, &seen);
  ASSERT_TRUE(start.started);
  ASSERT_TRUE(RealtimeSetup::joinThread(start.thread).ok);
  EXPECT_FALSE(start.scheduling.ok);
  EXPECT_EQ(seen.policy, SCHED_OTHER);
}

std::string statusField(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field, 0) == 0) {
      return line;
    }
  }
  return {};
}

TEST(RealtimeSetup, LockMemoryLocksOrExplains) {
  const RealtimeStepResult r = RealtimeSetup::lockMemory();
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  if (r.ok) {
    // ASan and TSan reserve terabytes of shadow memory with MAP_NORESERVE; mlockall(MCL_CURRENT |
    // MCL_FUTURE) then succeeds and the kernel reports VmLck: 0 kB for this process, so the VmLck check says
    // nothing here. The memory is unlocked again to leave the process as it was; the check runs in every
    // build without a sanitizer.
#if defined(__SANITIZE_ADDRESS__)
    const char* const sanitizer = "AddressSanitizer";
#else
    const char* const sanitizer = "ThreadSanitizer";
#endif
    static_cast<void>(munlockall());
    std::printf("SKIPPED under %s: mlockall ok, VmLck not checked (%s)\n", sanitizer,
                statusField("VmLck:").c_str());
    GTEST_SKIP() << sanitizer << ": VmLck is 0 kB after a successful mlockall (its shadow memory); "
                 << "checked in the release and debug builds";
  }
#endif
  if (r.ok) {
    const std::string locked = statusField("VmLck:");
    EXPECT_EQ(locked.find(" 0 kB"), std::string::npos) << "mlockall reported ok but " << locked;
    static_cast<void>(munlockall());
  } else {
    std::printf("degraded as designed: %s\n", r.text());
    EXPECT_TRUE(r.sys_errno == EPERM || r.sys_errno == ENOMEM) << r.sys_errno;
    EXPECT_NE(std::strstr(r.text(), "mlockall"), nullptr);
  }
}

}  // namespace
}  // namespace auv::hal::linux_backend
