// SocketCanPort.cpp — the only translation unit that speaks SocketCAN (struct can_frame, CAN_RAW options).
#include "hal/linux/SocketCanPort.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace auv::hal::linux_backend {
namespace {

constexpr std::uint64_t kNsPerSecond = 1'000'000'000U;
constexpr std::uint32_t kMaxStandardId = CAN_SFF_MASK;  // 0x7FF
constexpr std::uint32_t kMaxExtendedId = CAN_EFF_MASK;  // 0x1FFFFFFF
/// Errors met by the error filter: every class (bus-off, controller, protocol, ACK, restart, …); they
/// are only counted, and a controller reports bus errors only when berr-reporting is switched on.
constexpr can_err_mask_t kErrorMask = CAN_ERR_MASK;
/// Room for SCM_TIMESTAMPNS and SO_RXQ_OVFL control messages.
constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));

std::uint64_t readClockNs(clockid_t clock) {
  timespec ts{};
  static_cast<void>(clock_gettime(clock, &ts));
  return static_cast<std::uint64_t>(ts.tv_sec) * kNsPerSecond + static_cast<std::uint64_t>(ts.tv_nsec);
}

/// realtime − monotonic [ns], sampled as realtime, monotonic, realtime: a preemption between the reads
/// would shift the result by its length, so the tightest of kOffsetSamples brackets is used.
std::int64_t sampleRealMinusMonoNs() {
  constexpr int kOffsetSamples = 4;
  constexpr std::uint64_t kGoodBracketNs = 20'000U;  // tighter than that: stop sampling
  std::uint64_t best_gap = ~std::uint64_t{0};
  std::int64_t offset = 0;
  for (int i = 0; i < kOffsetSamples && best_gap > kGoodBracketNs; ++i) {
    const std::uint64_t r0 = readClockNs(CLOCK_REALTIME);
    const std::uint64_t m = readClockNs(CLOCK_MONOTONIC);
    const std::uint64_t r1 = readClockNs(CLOCK_REALTIME);
    const std::uint64_t gap = r1 >= r0 ? r1 - r0 : 0U;
    if (gap < best_gap) {
      best_gap = gap;
      offset = static_cast<std::int64_t>(r0 + gap / 2U) - static_cast<std::int64_t>(m);
    }
  }
  return offset;
}

bool isValidFdLength(std::uint8_t len) {
  if (len <= kCanClassicMaxData) {
    return true;
  }
  constexpr std::array<std::uint8_t, 7> kFdLengths{12U, 16U, 20U, 24U, 32U, 48U, 64U};
  return std::find(kFdLengths.begin(), kFdLengths.end(), len) != kFdLengths.end();
}

/// EAGAIN and EWOULDBLOCK are the same number on Linux, but POSIX allows them to differ.
bool isWouldBlock(int err) {
#if EAGAIN == EWOULDBLOCK
  return err == EAGAIN;
#else
  return err == EAGAIN || err == EWOULDBLOCK;
#endif
}

/// Errors after which the socket is useless until the interface is back.
bool isLinkError(int err) {
  return err == ENETDOWN || err == ENODEV || err == ENXIO || err == EBADF || err == ENOTCONN ||
         err == ENETUNREACH;
}

template <typename T>
bool setOption(int fd, int level, int name, const T& value) {
  return setsockopt(fd, level, name, &value, static_cast<socklen_t>(sizeof(value))) == 0;
}

}  // namespace

const char* toString(SocketCanOpenError error) {
  switch (error) {
    case SocketCanOpenError::kNone:
      return "ok";
    case SocketCanOpenError::kInvalidName:
      return "invalid interface name";
    case SocketCanOpenError::kTooManyFilters:
      return "too many CAN filters";
    case SocketCanOpenError::kNoCanSupport:
      return "kernel has no SocketCAN (AF_CAN/can-raw)";
    case SocketCanOpenError::kNoSuchInterface:
      return "no such interface";
    case SocketCanOpenError::kNotCanInterface:
      return "not a CAN interface";
    case SocketCanOpenError::kInterfaceDown:
      return "interface is down";
    case SocketCanOpenError::kSocketOption:
      return "setsockopt failed";
    case SocketCanOpenError::kBind:
      return "bind failed";
  }
  return "unknown";
}

SocketCanPort::SocketCanPort(const SocketCanConfig& config)
    : enable_fd_(config.enable_fd),
      receive_error_frames_(config.receive_error_frames),
      reconnect_interval_ns_(config.reconnect_interval_ns),
      rx_buffer_bytes_(config.rx_buffer_bytes),
      tx_buffer_bytes_(config.tx_buffer_bytes) {
  // A name that does not fit is remembered as empty and reported by open().
  if (!config.interface_name.empty() && config.interface_name.size() < name_.size()) {
    std::copy(config.interface_name.begin(), config.interface_name.end(), name_.begin());
    name_length_ = config.interface_name.size();
  }
  static_cast<void>(configure(config.filters));
}

bool SocketCanPort::configure(std::span<const CanIdFilter> filters) {
  filters_overflow_ = filters.size() > filters_.size();
  filter_count_ = std::min(filters.size(), filters_.size());
  std::copy_n(filters.begin(), filter_count_, filters_.begin());
  return !filters_overflow_;
}

SocketCanPort::~SocketCanPort() {
  closeSocket();
}

SocketCanOpenResult SocketCanPort::open() {
  wanted_open_ = true;
  closeSocket();
  last_open_ = openSocket();
  if (last_open_.ok()) {
    ever_opened_ = true;
  }
  return last_open_;
}

void SocketCanPort::close() {
  wanted_open_ = false;
  closeSocket();
}

void SocketCanPort::closeSocket() {
  if (fd_ >= 0) {
    static_cast<void>(::close(fd_));
  }
  fd_ = -1;
  ifindex_ = 0;
  status_.link_up = false;
  diagnostics_.fd_enabled = false;
}

SocketCanOpenResult SocketCanPort::openSocket() {
  if (name_length_ == 0U) {
    return {SocketCanOpenError::kInvalidName, 0};
  }
  if (filters_overflow_) {
    return {SocketCanOpenError::kTooManyFilters, 0};
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    diagnostics_.last_errno = errno;
    return {SocketCanOpenError::kNoCanSupport, errno};
  }
  const auto fail = [this, fd](SocketCanOpenError error) {
    const int err = errno;
    diagnostics_.last_errno = err;
    static_cast<void>(::close(fd));
    return SocketCanOpenResult{error, err};
  };

  ifreq request{};
  std::copy_n(name_.begin(), name_length_, request.ifr_name);
  if (ioctl(fd, SIOCGIFINDEX, &request) != 0) {
    return fail(SocketCanOpenError::kNoSuchInterface);
  }
  const int ifindex = request.ifr_ifindex;
  if (ioctl(fd, SIOCGIFMTU, &request) != 0) {
    return fail(SocketCanOpenError::kNoSuchInterface);
  }
  const int mtu = request.ifr_mtu;
  if (mtu != static_cast<int>(CAN_MTU) && mtu != static_cast<int>(CANFD_MTU)) {
    errno = EPROTOTYPE;
    return fail(SocketCanOpenError::kNotCanInterface);
  }
  if (ioctl(fd, SIOCGIFFLAGS, &request) != 0) {
    return fail(SocketCanOpenError::kNoSuchInterface);
  }
  if ((static_cast<unsigned>(request.ifr_flags) & IFF_UP) == 0U) {
    errno = ENETDOWN;
    return fail(SocketCanOpenError::kInterfaceDown);
  }

  if (filter_count_ > 0U) {
    std::array<can_filter, kMaxCanFilters> kernel_filters{};
    for (std::size_t i = 0U; i < filter_count_; ++i) {
      const CanIdFilter& f = filters_[i];
      // The format flag is part of the match and RTR frames never match (flag in mask, clear in id).
      const canid_t id_mask = f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
      kernel_filters[i].can_id = (f.id & id_mask) | (f.extended ? CAN_EFF_FLAG : 0U);
      kernel_filters[i].can_mask = (f.mask & id_mask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    const auto bytes = static_cast<socklen_t>(filter_count_ * sizeof(can_filter));
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.data(), bytes) != 0) {
      return fail(SocketCanOpenError::kSocketOption);
    }
  }
  const can_err_mask_t err_mask = receive_error_frames_ ? kErrorMask : 0U;
  const bool fd_enabled = enable_fd_ && mtu == static_cast<int>(CANFD_MTU);
  const int on = 1;
  if (!setOption(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, err_mask) ||
      (fd_enabled && !setOption(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, on)) ||
      !setOption(fd, SOL_SOCKET, SO_TIMESTAMPNS, on) || !setOption(fd, SOL_SOCKET, SO_RXQ_OVFL, on)) {
    return fail(SocketCanOpenError::kSocketOption);
  }
  if (rx_buffer_bytes_ > 0U && !setOption(fd, SOL_SOCKET, SO_RCVBUF, static_cast<int>(rx_buffer_bytes_))) {
    return fail(SocketCanOpenError::kSocketOption);
  }
  if (tx_buffer_bytes_ > 0U && !setOption(fd, SOL_SOCKET, SO_SNDBUF, static_cast<int>(tx_buffer_bytes_))) {
    return fail(SocketCanOpenError::kSocketOption);
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = ifindex;
  // sockaddr_can → sockaddr is the BSD socket API's own calling convention.
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    return fail(SocketCanOpenError::kBind);
  }

  fd_ = fd;
  ifindex_ = ifindex;
  last_drop_count_ = 0U;
  last_timestamp_ns_ = 0U;
  status_.link_up = true;
  status_.bus_off = false;  // unknown after (re)open: the controller reports again when it changes
  status_.error_passive = false;
  diagnostics_.fd_enabled = fd_enabled;
  return {};
}

void SocketCanPort::markLinkDown(int sys_errno) {
  diagnostics_.last_errno = sys_errno;
  status_.link_up = false;
}

IoResult SocketCanPort::send(const CanFrame& frame) {
  if (fd_ < 0 || !status_.link_up) {
    return IoResult::kError;
  }
  const std::uint32_t max_id = frame.extended ? kMaxExtendedId : kMaxStandardId;
  const bool length_ok = frame.fd ? isValidFdLength(frame.len) : frame.len <= kCanClassicMaxData;
  if (frame.id > max_id || !length_ok || (frame.fd && !diagnostics_.fd_enabled)) {
    ++diagnostics_.tx_invalid;
    return IoResult::kError;
  }
  const canid_t can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U);
  ssize_t sent = 0;
  std::size_t size = 0U;
  if (frame.fd) {
    canfd_frame out{};
    out.can_id = can_id;
    out.len = frame.len;
    out.flags = CANFD_BRS;
    std::copy_n(frame.data.begin(), frame.len, out.data);
    size = CANFD_MTU;
    sent = ::send(fd_, &out, size, MSG_DONTWAIT | MSG_NOSIGNAL);
  } else {
    can_frame out{};
    out.can_id = can_id;
    out.len = frame.len;
    std::copy_n(frame.data.begin(), frame.len, out.data);
    size = CAN_MTU;
    sent = ::send(fd_, &out, size, MSG_DONTWAIT | MSG_NOSIGNAL);
  }
  if (sent == static_cast<ssize_t>(size)) {
    return IoResult::kOk;
  }
  const int err = sent < 0 ? errno : EIO;
  diagnostics_.last_errno = err;
  if (err == ENOBUFS || err == EINTR || isWouldBlock(err)) {
    // Queue full (or a signal): the frame is dropped, never retried here — a newer one comes next tick.
    ++status_.tx_dropped;
    return IoResult::kWouldBlock;
  }
  if (isLinkError(err)) {
    markLinkDown(err);
  }
  return IoResult::kError;
}

IoResult SocketCanPort::receive(CanFrame& frame) {
  if (fd_ < 0 || !status_.link_up) {
    return IoResult::kError;
  }
  for (std::uint32_t read = 0U; read < kMaxReadsPerReceive; ++read) {
    canfd_frame in{};
    iovec vector{&in, sizeof(in)};
    alignas(cmsghdr) std::array<std::uint8_t, kControlBytes> control{};
    msghdr message{};
    message.msg_iov = &vector;
    message.msg_iovlen = 1U;
    message.msg_control = control.data();
    message.msg_controllen = control.size();
    const ssize_t n = recvmsg(fd_, &message, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (isWouldBlock(err)) {
        return IoResult::kWouldBlock;
      }
      if (err == EINTR) {
        continue;
      }
      // ENETDOWN (reported once when the interface goes down), ENODEV (unregistered) or worse.
      markLinkDown(err);
      return IoResult::kError;
    }

    std::uint64_t arrival_real_ns = 0U;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level != SOL_SOCKET) {
        continue;
      }
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        arrival_real_ns =
            static_cast<std::uint64_t>(ts.tv_sec) * kNsPerSecond + static_cast<std::uint64_t>(ts.tv_nsec);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0U;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        const std::uint32_t fresh = drops - last_drop_count_;  // the kernel counter wraps like ours
        last_drop_count_ = drops;
        diagnostics_.rx_socket_drops += fresh;
        status_.rx_overflows += fresh;
      }
    }

    const bool is_fd = n == static_cast<ssize_t>(CANFD_MTU);
    if (!is_fd && n != static_cast<ssize_t>(CAN_MTU)) {
      ++diagnostics_.rx_ignored;
      continue;
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0U) {
      handleErrorFrame(in.can_id, in.data);
      continue;
    }
    if ((in.can_id & CAN_RTR_FLAG) != 0U) {
      ++diagnostics_.rx_ignored;
      continue;
    }
    const bool extended = (in.can_id & CAN_EFF_FLAG) != 0U;
    const std::uint8_t max_len = is_fd ? kCanFdMaxData : kCanClassicMaxData;
    frame.id = in.can_id & (extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.extended = extended;
    frame.fd = is_fd;
    frame.len = std::min(in.len, max_len);
    frame.data.fill(0U);
    std::copy_n(in.data, frame.len, frame.data.begin());
    frame.timestamp_ns = arrival_real_ns == 0U ? 0U : toMonotonicNs(arrival_real_ns);
    return IoResult::kOk;
  }
  return IoResult::kWouldBlock;
}

std::uint64_t SocketCanPort::toMonotonicNs(std::uint64_t arrival_real_ns) {
  const std::uint64_t mono_now = readClockNs(CLOCK_MONOTONIC);
  if (!offset_valid_ || mono_now - offset_sampled_ns_ >= kOffsetRefreshNs) {
    real_minus_mono_ns_ = sampleRealMinusMonoNs();
    offset_sampled_ns_ = mono_now;
    offset_valid_ = true;
  }
  const std::int64_t converted = static_cast<std::int64_t>(arrival_real_ns) - real_minus_mono_ns_;
  std::uint64_t t = converted > 0 ? static_cast<std::uint64_t>(converted) : 0U;
  // Frames leave one socket queue in arrival order: keep their times in that order across an offset
  // refresh, and never later than now.
  t = std::min(std::max(t, last_timestamp_ns_), mono_now);
  last_timestamp_ns_ = t;
  return t;
}

void SocketCanPort::handleErrorFrame(std::uint32_t can_id, const std::uint8_t* data) {
  ++status_.error_frames;
  if ((can_id & CAN_ERR_BUSOFF) != 0U) {
    status_.bus_off = true;
  }
  if ((can_id & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t detail = data[1];
    if ((detail & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0U) {
      ++status_.rx_overflows;
    }
    if ((detail & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      status_.error_passive = true;
    }
    if ((detail & CAN_ERR_CRTL_ACTIVE) != 0U) {
      status_.error_passive = false;
    }
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0U) {
    status_.bus_off = false;
    status_.error_passive = false;
  }
}

bool SocketCanPort::service(std::uint64_t now_ns) {
  if (!wanted_open_) {
    return false;
  }
  if (attempted_ && now_ns - last_attempt_ns_ < reconnect_interval_ns_) {
    return status_.link_up;
  }
  attempted_ = true;
  last_attempt_ns_ = now_ns;

  if (fd_ >= 0 && status_.link_up) {
    // Supervision: catch a down or re-created interface even when no traffic has reported it yet.
    ifreq request{};
    std::copy_n(name_.begin(), name_length_, request.ifr_name);
    const bool flags_ok = ioctl(fd_, SIOCGIFFLAGS, &request) == 0;
    const bool up = flags_ok && (static_cast<unsigned>(request.ifr_flags) & IFF_UP) != 0U;
    const bool same_device = ioctl(fd_, SIOCGIFINDEX, &request) == 0 && request.ifr_ifindex == ifindex_;
    if (up && same_device) {
      return true;
    }
    markLinkDown(flags_ok ? ENETDOWN : errno);
  }

  ++diagnostics_.reconnect_attempts;
  closeSocket();
  last_open_ = openSocket();
  if (last_open_.ok()) {
    if (ever_opened_) {
      ++status_.reconnects;
    }
    ever_opened_ = true;
  }
  return status_.link_up;
}

WaitResult SocketCanPort::waitReadable(std::uint64_t timeout_ns) {
  if (fd_ < 0) {
    return WaitResult::kCannotWait;
  }
  pollfd entry{fd_, POLLIN, 0};
  timespec timeout{};
  timeout.tv_sec = static_cast<time_t>(timeout_ns / kNsPerSecond);
  timeout.tv_nsec = static_cast<long>(timeout_ns % kNsPerSecond);
  const int rc = ppoll(&entry, 1U, &timeout, nullptr);
  return rc > 0 ? WaitResult::kReadable : WaitResult::kTimeout;
}

}  // namespace auv::hal::linux_backend
