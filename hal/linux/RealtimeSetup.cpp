// RealtimeSetup.cpp — mlockall, SCHED_FIFO thread creation with explicit scheduling, CPU affinity.
#include "hal/linux/RealtimeSetup.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <system_error>

namespace auv::hal::linux_backend {
namespace {

[[gnu::format(printf, 3, 4)]] void fail(RealtimeStepResult& result, int err, const char* format, ...) {
  result.ok = false;
  result.sys_errno = err;
  va_list args;
  va_start(args, format);
  static_cast<void>(std::vsnprintf(result.message.data(), result.message.size(), format, args));
  va_end(args);
}

void succeed(RealtimeStepResult& result) {
  result.ok = true;
  result.sys_errno = 0;
  result.message.fill('\0');
}

/// strerror's text without strerror's shared buffer: the loop thread may already run when this reports.
std::string errorText(int err) {
  return std::generic_category().message(err);
}

/// Builds the attributes for one creation attempt. Returns 0 or the failing pthread error number.
int buildAttributes(pthread_attr_t& attr, const RealtimeThreadOptions& options, bool use_fifo, bool use_cpu) {
  int rc = pthread_attr_init(&attr);
  if (rc != 0) {
    return rc;
  }
  if (options.stack_bytes > 0U) {
    rc = pthread_attr_setstacksize(&attr, options.stack_bytes);
    if (rc != 0) {
      return rc;
    }
  }
  if (use_fifo) {
    // Without PTHREAD_EXPLICIT_SCHED the new thread inherits the creator's policy and ignores these.
    sched_param param{};
    param.sched_priority = options.fifo_priority;
    rc = pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    if (rc == 0) {
      rc = pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    }
    if (rc == 0) {
      rc = pthread_attr_setschedparam(&attr, &param);
    }
    if (rc != 0) {
      return rc;
    }
  }
  if (use_cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(options.cpu), &set);
    rc = pthread_attr_setaffinity_np(&attr, sizeof(set), &set);
  }
  return rc;
}

}  // namespace

RealtimeStepResult RealtimeSetup::lockMemory() {
  RealtimeStepResult result;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    succeed(result);
    return result;
  }
  const int err = errno;
  fail(result, err, "mlockall failed (%s): memory may page-fault in the loop; %s", errorText(err).c_str(),
       err == ENOMEM ? "raise RLIMIT_MEMLOCK (systemd LimitMEMLOCK=infinity)"
                     : "grant CAP_IPC_LOCK or raise RLIMIT_MEMLOCK");
  return result;
}

RealtimeThreadStart RealtimeSetup::startThread(const RealtimeThreadOptions& options, ThreadEntry entry,
                                               void* arg) {
  RealtimeThreadStart start;
  bool use_fifo = options.fifo_priority != 0;
  bool use_cpu = options.cpu >= 0;

  if (use_fifo) {
    const int lo = sched_get_priority_min(SCHED_FIFO);
    const int hi = sched_get_priority_max(SCHED_FIFO);
    if (options.fifo_priority < lo || options.fifo_priority > hi) {
      fail(start.scheduling, EINVAL, "SCHED_FIFO priority %d outside %d..%d: running at normal priority",
           options.fifo_priority, lo, hi);
      use_fifo = false;
    }
  } else {
    fail(start.scheduling, 0, "SCHED_FIFO not requested (priority 0)");
  }
  if (use_cpu) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    const bool known = sched_getaffinity(0, sizeof(allowed), &allowed) == 0;
    if (options.cpu >= CPU_SETSIZE || !known || !CPU_ISSET(static_cast<std::size_t>(options.cpu), &allowed)) {
      fail(start.affinity, EINVAL, "CPU %d is not in this process's allowed set: loop thread not pinned",
           options.cpu);
      use_cpu = false;
    }
  } else {
    fail(start.affinity, 0, "no CPU affinity requested");
  }

  // At most three attempts: as asked; without FIFO if that was refused; without affinity if still refused.
  for (int attempt = 0; attempt < 3; ++attempt) {
    pthread_attr_t attr;
    int rc = buildAttributes(attr, options, use_fifo, use_cpu);
    if (rc == 0) {
      rc = pthread_create(&start.thread, &attr, entry, arg);
    }
    static_cast<void>(pthread_attr_destroy(&attr));
    if (rc == 0) {
      start.started = true;
      succeed(start.creation);
      if (use_fifo) {
        succeed(start.scheduling);
      }
      if (use_cpu) {
        succeed(start.affinity);
      }
      return start;
    }
    if (rc == EPERM && use_fifo) {
      fail(start.scheduling, rc,
           "SCHED_FIFO priority %d not permitted (%s): loop runs at normal priority; grant CAP_SYS_NICE or "
           "raise RLIMIT_RTPRIO (systemd LimitRTPRIO=)",
           options.fifo_priority, errorText(rc).c_str());
      use_fifo = false;
    } else if (use_cpu) {
      fail(start.affinity, rc, "pinning to CPU %d refused (%s): loop thread not pinned", options.cpu,
           errorText(rc).c_str());
      use_cpu = false;
    } else {
      fail(start.creation, rc, "pthread_create failed: %s", errorText(rc).c_str());
      return start;
    }
  }
  fail(start.creation, EAGAIN, "pthread_create failed after dropping FIFO and affinity");
  return start;
}

RealtimeStepResult RealtimeSetup::joinThread(pthread_t thread, void** result) {
  RealtimeStepResult step;
  const int rc = pthread_join(thread, result);
  if (rc == 0) {
    succeed(step);
  } else {
    fail(step, rc, "pthread_join failed: %s", errorText(rc).c_str());
  }
  return step;
}

}  // namespace auv::hal::linux_backend
