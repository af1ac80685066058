// VcanTestSupport.hpp — shared helpers for the SocketCAN HIL tests: which interface to use (vcan-run
// exports AUV_CAN_IF), shell commands for ip/tc/can-utils, bounded waits, and a raw CAN_RAW peer socket
// written independently of SocketCanPort (so a bug there cannot hide itself on both ends).
#pragma once

#include <gtest/gtest.h>
#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/linux/SocketCanPort.hpp"

namespace auv::hal::linux_backend::test {

inline std::string canInterface() {
  const char* name = std::getenv("AUV_CAN_IF");
  return name != nullptr && name[0] != '\0' ? std::string(name) : std::string("vcan0");
}

/// True inside the vcan-run UML guest, where we are root and own the kernel: set-up failures are bugs.
inline bool insideUml() {
  const char* backend = std::getenv("AUV_HIL_BACKEND");
  return backend != nullptr && std::string(backend) == "uml";
}

/// Run a shell command; true when it exits 0.
inline bool shell(const std::string& command) {
  // NOLINTNEXTLINE(cert-env33-c): tests drive ip(8), tc(8) and can-utils on purpose.
  return std::system(command.c_str()) == 0;
}

/// Skip (on a shared host interface without privileges) or fail (inside UML) when `command` fails.
#define AUV_REQUIRE_SHELL(command)                                              \
  do {                                                                          \
    const std::string auv_cmd_ = (command);                                     \
    if (!::auv::hal::linux_backend::test::shell(auv_cmd_)) {                    \
      if (::auv::hal::linux_backend::test::insideUml()) {                       \
        FAIL() << "set-up command failed: " << auv_cmd_;                        \
      }                                                                         \
      GTEST_SKIP() << "needs CAP_NET_ADMIN / tools on this host: " << auv_cmd_; \
    }                                                                           \
  } while (false)

/// Receive one data frame, waiting at most `timeout` (error frames are consumed on the way).
inline IoResult receiveWithin(SocketCanPort& port, CanFrame& frame,
                              std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (int i = 0; i < 100000; ++i) {
    const IoResult r = port.receive(frame);
    if (r != IoResult::kWouldBlock) {
      return r;
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) {
      break;
    }
    static_cast<void>(port.waitReadable(
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(left).count())));
  }
  return IoResult::kWouldBlock;
}

inline CanFrame makeFrame(std::uint32_t id, std::uint8_t len, bool fd = false, bool extended = false,
                          std::uint8_t seed = 1U) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.fd = fd;
  f.extended = extended;
  for (std::size_t i = 0U; i < len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(seed + i * 7U);
  }
  return f;
}

inline SocketCanConfig defaultConfig(const std::string& ifname) {
  SocketCanConfig c;
  c.interface_name = ifname;
  return c;
}

/// Minimal CAN_RAW socket used as an independent peer (classic frames only, blocking-free writes).
class RawPeer {
 public:
  explicit RawPeer(const std::string& ifname) {
    fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (fd_ < 0) {
      return;
    }
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(if_nametoindex(ifname.c_str()));
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawPeer() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;

  [[nodiscard]] bool ok() const { return fd_ >= 0; }

  /// Send a classic frame with a raw kernel can_id (may carry CAN_ERR_FLAG / CAN_RTR_FLAG).
  bool sendRaw(canid_t can_id, const std::array<std::uint8_t, 8>& data, std::uint8_t len = 8U) {
    can_frame f{};
    f.can_id = can_id;
    f.len = len;
    std::memcpy(f.data, data.data(), len);
    return ::write(fd_, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
  }

 private:
  int fd_ = -1;
};

}  // namespace auv::hal::linux_backend::test
