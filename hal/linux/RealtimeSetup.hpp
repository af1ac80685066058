// RealtimeSetup.hpp — the real-time checklist of docs/realtime-and-can.md §2 as calls that report instead of
// fail: lock memory (mlockall), start the loop thread with SCHED_FIFO (PTHREAD_EXPLICIT_SCHED, without which
// the attributes are silently ignored) and pin it to a CPU. Each step returns whether it took effect and,
// when it did not (no CAP_SYS_NICE / RLIMIT_RTPRIO, no CAP_IPC_LOCK / RLIMIT_MEMLOCK, CPU not allowed),
// a one-line message the caller prints once as a warning. The library itself never prints.
#pragma once

#include <pthread.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace auv::hal::linux_backend {

struct RealtimeStepResult {
  bool ok = false;
  int sys_errno = 0;                //!< errno of the failing call; 0 when ok or not attempted
  std::array<char, 192> message{};  //!< empty when ok; otherwise what happened and how to allow it
  [[nodiscard]] const char* text() const { return message.data(); }
};

struct RealtimeThreadOptions {
  int fifo_priority = 80;        //!< SCHED_FIFO priority 1…99; 0 = do not ask for SCHED_FIFO
  int cpu = -1;                  //!< CPU to pin to; -1 = no affinity
  std::size_t stack_bytes = 0U;  //!< 0 = default stack; else at least PTHREAD_STACK_MIN
};

struct RealtimeThreadStart {
  bool started = false;  //!< the thread runs (possibly without FIFO / affinity, see below)
  pthread_t thread{};
  RealtimeStepResult creation;    //!< why it did not start, when started is false
  RealtimeStepResult scheduling;  //!< SCHED_FIFO at the requested priority, or why not
  RealtimeStepResult affinity;    //!< pinned to the requested CPU, or why not
};

using ThreadEntry = void* (*)(void*);

class RealtimeSetup {
 public:
  /// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults from swapped-out or lazily mapped memory later.
  /// Call before starting the loop thread, after static buffers exist.
  [[nodiscard]] static RealtimeStepResult lockMemory();

  /// Start `entry(arg)` on a new thread with SCHED_FIFO at options.fifo_priority, pinned to
  /// options.cpu. When FIFO is not permitted the thread still starts at normal priority (scheduling.ok
  /// false, with a message); an unusable CPU starts it unpinned. Join it with joinThread().
  [[nodiscard]] static RealtimeThreadStart startThread(const RealtimeThreadOptions& options,
                                                       ThreadEntry entry, void* arg);

  /// pthread_join; returns the thread's result through `result` when not null.
  [[nodiscard]] static RealtimeStepResult joinThread(pthread_t thread, void** result = nullptr);
};

}  // namespace auv::hal::linux_backend
