// SockoptShim.cpp — test infrastructure for HIL group h (tests/hil/hil_aarch64.py), never linked into a
// product. A shared library preloaded into the cross-built aarch64 auv_fw while it runs under qemu-user.
//
// Why it exists: Debian 12's qemu-user (7.2, and 10.0 from bookworm-backports alike) creates CAN_RAW
// sockets and passes their reads, writes, polls and interface ioctls through to the kernel, but answers
// every setsockopt at level SOL_CAN_RAW (CAN_RAW_FILTER, CAN_RAW_ERR_FILTER, CAN_RAW_FD_FRAMES), and the
// SOL_SOCKET options it has no table entry for (SO_TIMESTAMPNS, SO_RXQ_OVFL), with ENOPROTOOPT instead of
// translating them (docs/vehicle-computer.md). The options are plain data whose layout and numbers are the
// same on aarch64 and x86-64 (struct can_filter is two 32-bit words; the others are one int; both use the
// generic socket option numbers), so nothing needs translating: the kernel only has to receive them.
//
// What it does: it wraps libc's setsockopt. A call that succeeds, or fails for any other reason, or at any
// other level, is returned unchanged. Only when the real call fails with ENOPROTOOPT at level SOL_CAN_RAW
// or SOL_SOCKET does the shim pass the same socket (SCM_RIGHTS, which qemu-user does translate) with the
// level, option name and option bytes to a native helper on the Unix socket named by AUV_SOCKOPT_HELPER. The
// helper calls setsockopt on that socket in the kernel and answers with the result and errno, which the shim
// returns as its own. The socket is the same open file in both processes, so the option lands on the
// socket auv_fw goes on to bind and use. Everything else the firmware does (open, bind, reconnect, every
// frame it reads and writes) is the aarch64 code itself.
//
// AUV_SOCKOPT_HELPER names the helper's socket; a leading '@' means the abstract namespace (the name, with
// its terminating NUL, after a NUL byte), which needs no file system: the User-Mode Linux guest's files are
// the host's, through hostfs. Without AUV_SOCKOPT_HELPER in the environment the shim changes nothing.
#include <dlfcn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace {

constexpr int kSolCanRaw = 101;               // SOL_CAN_RAW = SOL_CAN_BASE (100) + CAN_RAW (1), linux/can.h
constexpr std::size_t kMaxOptionBytes = 512;  // 64 CAN filters of 8 bytes: more than SocketCanPort sets

/// The request: three 32-bit words (level, option name, option length), then the option bytes.
struct Request {
  std::int32_t level;
  std::int32_t name;
  std::uint32_t length;
  std::array<unsigned char, kMaxOptionBytes> bytes;
};

/// The answer: the helper's setsockopt result and, when it is -1, its errno.
struct Answer {
  std::int32_t result;
  std::int32_t error;
};

using SetsockoptFn = int (*)(int, int, int, const void*, socklen_t);

SetsockoptFn realSetsockopt() {
  // dlsym returns an object pointer; POSIX guarantees it converts to the function's pointer type.
  static const auto real = reinterpret_cast<SetsockoptFn>(dlsym(RTLD_NEXT, "setsockopt"));  // NOLINT
  return real;
}

/// Forward one option to the helper; -1 with errno set on any failure of the forwarding itself.
int forward(const char* helper_path, int fd, int level, int name, const void* value, socklen_t length) {
  if (length > kMaxOptionBytes || (length > 0U && value == nullptr)) {
    errno = EINVAL;
    return -1;
  }
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::size_t path_length = std::strlen(helper_path);
  if (path_length + 1U > sizeof(address.sun_path)) {
    errno = ENAMETOOLONG;
    return -1;
  }
  // The name with its NUL; for '@name', a NUL byte, then "name" and its NUL: the exact abstract name, and
  // one that qemu-user's sockaddr fix-up (which appends a NUL to a name that lacks one) leaves alone.
  std::memcpy(address.sun_path, helper_path, path_length + 1U);
  if (helper_path[0] == '@') {
    address.sun_path[0] = '\0';
  }
  const auto address_length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path_length + 1U);
  const int link = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (link < 0) {
    return -1;
  }
  Request request{};
  request.level = level;
  request.name = name;
  request.length = length;
  if (length > 0U) {
    std::memcpy(request.bytes.data(), value, length);
  }
  iovec part{};
  part.iov_base = &request;
  part.iov_len = offsetof(Request, bytes) + length;
  alignas(cmsghdr) std::array<unsigned char, CMSG_SPACE(sizeof(int))> control{};
  msghdr message{};
  message.msg_iov = &part;
  message.msg_iovlen = 1;
  message.msg_control = control.data();
  message.msg_controllen = control.size();
  cmsghdr* rights = CMSG_FIRSTHDR(&message);
  rights->cmsg_level = SOL_SOCKET;
  rights->cmsg_type = SCM_RIGHTS;
  rights->cmsg_len = CMSG_LEN(sizeof(int));
  std::memcpy(CMSG_DATA(rights), &fd, sizeof(int));

  Answer answer{};
  // sockaddr_un → sockaddr is the socket API's own calling convention.
  const bool ok =
      ::connect(link, reinterpret_cast<const sockaddr*>(&address), address_length) == 0 &&  // NOLINT
      ::sendmsg(link, &message, MSG_NOSIGNAL) == static_cast<ssize_t>(part.iov_len) &&
      ::recv(link, &answer, sizeof(answer), 0) == static_cast<ssize_t>(sizeof(answer));
  const int forward_error = errno;
  static_cast<void>(::close(link));
  if (!ok) {
    errno = forward_error;
    return -1;
  }
  if (answer.result != 0) {
    errno = answer.error;
    return -1;
  }
  return 0;
}

}  // namespace

extern "C" int setsockopt(int fd, int level, int name, const void* value, socklen_t length) {
  const SetsockoptFn real = realSetsockopt();
  if (real == nullptr) {
    errno = ENOSYS;
    return -1;
  }
  const int result = real(fd, level, name, value, length);
  if (result == 0 || errno != ENOPROTOOPT || (level != kSolCanRaw && level != SOL_SOCKET)) {
    return result;
  }
  const char* helper_path = std::getenv("AUV_SOCKOPT_HELPER");  // NOLINT(concurrency-mt-unsafe): read-only
  if (helper_path == nullptr || helper_path[0] == '\0') {
    errno = ENOPROTOOPT;
    return -1;
  }
  return forward(helper_path, fd, level, name, value, length);
}
