// SdNotify.cpp — see SdNotify.hpp.
#include "hal/linux/SdNotify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace auv::hal::linux_backend {

SdNotify::SdNotify(std::string socket_path) : path_(std::move(socket_path)) {}

SdNotify SdNotify::fromEnvironment() {
  const char* p = std::getenv("NOTIFY_SOCKET");
  return SdNotify(p != nullptr ? std::string(p) : std::string());
}

int SdNotify::send(std::string_view message) const {
  if (path_.empty()) {
    return 0;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path_.size() > sizeof(addr.sun_path) || (path_[0] != '@' && path_.size() == sizeof(addr.sun_path))) {
    return ENAMETOOLONG;  // a filesystem path needs its terminating NUL inside sun_path
  }
  std::memcpy(addr.sun_path, path_.data(), path_.size());
  socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path_.size());
  if (path_[0] == '@') {
    addr.sun_path[0] = '\0';  // abstract namespace: the name is exactly the bytes after the NUL
  } else {
    len = static_cast<socklen_t>(len + 1U);
  }
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return errno;
  }
  const ssize_t sent = ::sendto(fd, message.data(), message.size(), MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&addr), len);
  const int err = sent < 0 ? errno : (static_cast<std::size_t>(sent) == message.size() ? 0 : EMSGSIZE);
  ::close(fd);
  return err;
}

std::uint64_t parseWatchdogUsec(const char* usec_text, const char* pid_text, long own_pid) {
  if (usec_text == nullptr || *usec_text == '\0') {
    return 0U;
  }
  if (pid_text != nullptr) {
    char* end = nullptr;
    errno = 0;
    const long pid = std::strtol(pid_text, &end, 10);
    if (errno != 0 || end == pid_text || *end != '\0' || pid != own_pid) {
      return 0U;
    }
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long usec = std::strtoull(usec_text, &end, 10);
  if (errno != 0 || end == usec_text || *end != '\0' || usec_text[0] == '-') {
    return 0U;
  }
  return static_cast<std::uint64_t>(usec);
}

std::uint64_t watchdogUsecFromEnvironment() {
  return parseWatchdogUsec(std::getenv("WATCHDOG_USEC"), std::getenv("WATCHDOG_PID"),
                           static_cast<long>(::getpid()));
}

HeartbeatWatchdog::HeartbeatWatchdog(std::uint64_t watchdog_usec, std::uint64_t now_ns,
                                     std::uint64_t heartbeat)
    : interval_ns_(watchdog_usec * 1000U / 2U), next_ns_(now_ns + interval_ns_), last_heartbeat_(heartbeat) {}

bool HeartbeatWatchdog::ping(std::uint64_t now_ns, std::uint64_t heartbeat) {
  if (interval_ns_ == 0U || now_ns < next_ns_) {
    return false;
  }
  next_ns_ = now_ns + interval_ns_;
  const bool advanced = heartbeat != last_heartbeat_;
  last_heartbeat_ = heartbeat;
  if (!advanced) {
    ++misses_;
  }
  return advanced;
}

}  // namespace auv::hal::linux_backend
