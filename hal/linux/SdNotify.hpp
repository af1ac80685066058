// SdNotify.hpp — the systemd notification protocol without libsystemd (docs/packaging.md): one SOCK_DGRAM
// datagram per message to the AF_UNIX socket named by $NOTIFY_SOCKET ("READY=1", "WATCHDOG=1",
// "STOPPING=1", "STATUS=…"); a leading '@' names a socket in the abstract namespace. With no
// $NOTIFY_SOCKET (not started by systemd, or Type= is not notify) every call is a no-op.
// HeartbeatWatchdog decides when a WATCHDOG=1 may be sent: at half of $WATCHDOG_USEC, and only when the
// observed heartbeat (the loop's iteration count) moved since the last decision, so a stalled loop stops
// the pings and systemd's WatchdogSec= kills and restarts the service.
// Main thread only (not for the real-time loop: send() is a system call).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace auv::hal::linux_backend {

class SdNotify {
 public:
  /// Disabled (every send() a no-op).
  SdNotify() = default;
  /// `socket_path` as $NOTIFY_SOCKET spells it: "/run/…" or "@abstract"; empty = disabled.
  explicit SdNotify(std::string socket_path);
  /// From $NOTIFY_SOCKET (read once, here).
  [[nodiscard]] static SdNotify fromEnvironment();

  [[nodiscard]] bool enabled() const { return !path_.empty(); }
  /// Sends `message` as one datagram. Returns 0 on success or when disabled, else the errno of the failing
  /// call (ENAMETOOLONG for a path longer than sun_path).
  int send(std::string_view message) const;

 private:
  std::string path_;
};

/// The watchdog period systemd asks for, from $WATCHDOG_USEC [µs]; 0 when unset, malformed or meant for
/// another process ($WATCHDOG_PID set and not ours), as sd_watchdog_enabled(3) reads them.
[[nodiscard]] std::uint64_t watchdogUsecFromEnvironment();
/// The same rule on given values (`pid_text` may be null = unset).
[[nodiscard]] std::uint64_t parseWatchdogUsec(const char* usec_text, const char* pid_text, long own_pid);

class HeartbeatWatchdog {
 public:
  /// `watchdog_usec` from watchdogUsecFromEnvironment(); 0 = no watchdog (ping() is never true).
  /// Checks every watchdog_usec / 2, starting `now_ns` + that interval.
  HeartbeatWatchdog(std::uint64_t watchdog_usec, std::uint64_t now_ns, std::uint64_t heartbeat);

  [[nodiscard]] bool enabled() const { return interval_ns_ != 0U; }
  [[nodiscard]] std::uint64_t intervalNs() const { return interval_ns_; }  //!< [ns] half of WATCHDOG_USEC
  /// Call often (more often than intervalNs()). True when a check is due and `heartbeat` differs from the
  /// value at the previous check: the caller then sends WATCHDOG=1. A check that finds the heartbeat
  /// unchanged returns false and counts a miss.
  [[nodiscard]] bool ping(std::uint64_t now_ns, std::uint64_t heartbeat);
  [[nodiscard]] std::uint64_t misses() const { return misses_; }

 private:
  std::uint64_t interval_ns_ = 0U;
  std::uint64_t next_ns_ = 0U;
  std::uint64_t last_heartbeat_ = 0U;
  std::uint64_t misses_ = 0U;
};

}  // namespace auv::hal::linux_backend
