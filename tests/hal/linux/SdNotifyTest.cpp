// SdNotifyTest.cpp — the sd_notify sender against a real listening AF_UNIX datagram socket (a filesystem
// path and an abstract name, as systemd may hand out either), the no-op without $NOTIFY_SOCKET, the
// $WATCHDOG_USEC / $WATCHDOG_PID rule, and the heartbeat watchdog: pings at half the period only while the
// heartbeat moves (docs/packaging.md).
#include "hal/linux/SdNotify.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

namespace auv::hal::linux_backend {
namespace {

constexpr std::uint64_t kMs = 1'000'000U;  // [ns]

/// A bound SOCK_DGRAM listener, like systemd's notification socket.
class Listener {
 public:
  explicit Listener(const std::string& name) : name_(name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, name.data(), name.size());
    socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    if (name[0] == '@') {
      addr.sun_path[0] = '\0';
    } else {
      ::unlink(name.c_str());
      len = static_cast<socklen_t>(len + 1U);
    }
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) == 0;
  }
  ~Listener() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    if (name_[0] != '@') {
      ::unlink(name_.c_str());
    }
  }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  [[nodiscard]] bool bound() const { return bound_; }
  /// The next datagram, or "<none>" after 1 s.
  std::string receive() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) {
      return "<none>";
    }
    char buf[256];
    const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
    return n < 0 ? std::string("<error>") : std::string(buf, static_cast<std::size_t>(n));
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

std::string tempSocketPath() {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/sdnotify_test_" + std::to_string(::getpid()) +
         ".sock";
}

TEST(SdNotify, SendsEachMessageAsOneDatagramToAFilesystemSocket) {
  Listener l(tempSocketPath());
  ASSERT_TRUE(l.bound());
  const SdNotify n(tempSocketPath());
  ASSERT_TRUE(n.enabled());
  EXPECT_EQ(n.send("READY=1"), 0);
  EXPECT_EQ(n.send("WATCHDOG=1"), 0);
  EXPECT_EQ(n.send("STOPPING=1"), 0);
  EXPECT_EQ(l.receive(), "READY=1");
  EXPECT_EQ(l.receive(), "WATCHDOG=1");
  EXPECT_EQ(l.receive(), "STOPPING=1");
  EXPECT_EQ(l.receive(), "<none>");
}

TEST(SdNotify, LeadingAtNamesTheAbstractNamespace) {
  const std::string name = "@auv_sdnotify_test_" + std::to_string(::getpid());
  Listener l(name);
  ASSERT_TRUE(l.bound());
  EXPECT_EQ(SdNotify(name).send("READY=1"), 0);
  EXPECT_EQ(l.receive(), "READY=1");
}

TEST(SdNotify, ReadsNotifySocketFromTheEnvironment) {
  Listener l(tempSocketPath());
  ASSERT_TRUE(l.bound());
  ASSERT_EQ(::setenv("NOTIFY_SOCKET", tempSocketPath().c_str(), 1), 0);
  const SdNotify n = SdNotify::fromEnvironment();
  ::unsetenv("NOTIFY_SOCKET");
  EXPECT_TRUE(n.enabled());
  EXPECT_EQ(n.send("WATCHDOG=1"), 0);
  EXPECT_EQ(l.receive(), "WATCHDOG=1");
}

TEST(SdNotify, IsANoOpWithoutNotifySocket) {
  ::unsetenv("NOTIFY_SOCKET");
  const SdNotify n = SdNotify::fromEnvironment();
  EXPECT_FALSE(n.enabled());
  EXPECT_EQ(n.send("READY=1"), 0);
}

TEST(SdNotify, ReportsTheErrnoWhenNobodyListens) {
  const SdNotify n(tempSocketPath() + ".absent");
  EXPECT_EQ(n.send("READY=1"), ENOENT);
  EXPECT_EQ(SdNotify("/" + std::string(200, 'x')).send("READY=1"), ENAMETOOLONG);
}

TEST(SdNotify, WatchdogUsecFollowsSdWatchdogEnabled) {
  EXPECT_EQ(parseWatchdogUsec(nullptr, nullptr, 42), 0U);
  EXPECT_EQ(parseWatchdogUsec("2000000", nullptr, 42), 2'000'000U);
  EXPECT_EQ(parseWatchdogUsec("2000000", "42", 42), 2'000'000U);
  EXPECT_EQ(parseWatchdogUsec("2000000", "41", 42), 0U) << "meant for another process";
  EXPECT_EQ(parseWatchdogUsec("2s", nullptr, 42), 0U);
  EXPECT_EQ(parseWatchdogUsec("-5", nullptr, 42), 0U);
  ASSERT_EQ(::setenv("WATCHDOG_USEC", "3000000", 1), 0);
  ::unsetenv("WATCHDOG_PID");
  EXPECT_EQ(watchdogUsecFromEnvironment(), 3'000'000U);
  ::unsetenv("WATCHDOG_USEC");
  EXPECT_EQ(watchdogUsecFromEnvironment(), 0U);
}

TEST(HeartbeatWatchdog, PingsAtHalfThePeriodWhileTheHeartbeatAdvances) {
  HeartbeatWatchdog w(2'000'000U, 0U, 0U);  // WatchdogSec=2s → check every 1 s
  ASSERT_TRUE(w.enabled());
  EXPECT_EQ(w.intervalNs(), 1000U * kMs);
  EXPECT_FALSE(w.ping(999U * kMs, 10U)) << "not due yet";
  EXPECT_TRUE(w.ping(1000U * kMs, 10U));
  EXPECT_FALSE(w.ping(1500U * kMs, 20U)) << "next check is 1 s after the last";
  EXPECT_TRUE(w.ping(2000U * kMs, 20U));
  EXPECT_EQ(w.misses(), 0U);
}

TEST(HeartbeatWatchdog, AStalledHeartbeatStopsThePings) {
  HeartbeatWatchdog w(2'000'000U, 0U, 5U);
  EXPECT_TRUE(w.ping(1000U * kMs, 6U));
  EXPECT_FALSE(w.ping(2000U * kMs, 6U)) << "loop stalled: no WATCHDOG=1, systemd restarts the service";
  EXPECT_FALSE(w.ping(3000U * kMs, 6U));
  EXPECT_EQ(w.misses(), 2U);
  EXPECT_TRUE(w.ping(4000U * kMs, 7U)) << "moving again";
  HeartbeatWatchdog never(2'000'000U, 0U, 5U);
  EXPECT_FALSE(never.ping(1000U * kMs, 5U)) << "no iteration since start-up: no ping";
}

TEST(HeartbeatWatchdog, DisabledWithoutWatchdogUsec) {
  HeartbeatWatchdog w(0U, 0U, 0U);
  EXPECT_FALSE(w.enabled());
  EXPECT_FALSE(w.ping(10'000U * kMs, 1U));
}

}  // namespace
}  // namespace auv::hal::linux_backend
