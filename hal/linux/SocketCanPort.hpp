// SocketCanPort.hpp — hal::CanPort over Linux SocketCAN (CAN_RAW), docs/protocol.md §2.
//
// Contract per call (the tight path, called from the 1 kHz loop):
//   send()    one non-blocking send(MSG_DONTWAIT). A full queue (ENOBUFS from the qdisc/driver, EAGAIN
//             from the socket send buffer) drops the frame, counts tx_dropped and returns kWouldBlock —
//             never a retry, never a wait. ENETDOWN/ENODEV/ENXIO mark the link down and return kError.
//   receive() at most kMaxReadsPerReceive non-blocking recvmsg(); error frames met on the way update
//             status() and are consumed; returns the first data frame, kWouldBlock, or kError (link down).
//   While the link is down both return kError at once, without a system call.
// Off the tight path (e.g. every loop iteration after write, or from a slower task in the same thread):
//   service(now_ns) checks the interface and re-opens the socket once it is up again, at most once per
//   reconnect_interval_ns. It costs one ioctl per interval while the link is up.
//
// Receive timestamps: the kernel stamps frames on arrival with CLOCK_REALTIME (SO_TIMESTAMPNS). We
// convert each one to CLOCK_MONOTONIC (hal::Clock's time base) by subtracting the realtime−monotonic
// offset, sampled from bracketed realtime/monotonic/realtime reads (tightest of a few) and refreshed
// every kOffsetRefreshNs. Error: half the bracket (µs) plus any realtime step in the last refresh
// interval (an NTP slew is ppm; a step — date(1), first NTP sync — lasts until the next refresh).
// Times from one port never decrease (the socket queue is in arrival order) and never lie in the future.
//
// Local loopback stays on (kernel default): on vcan another process on the host sees our frames only
// through it (docs/realtime-and-can.md §3). Our own frames are not received back (CAN_RAW_RECV_OWN_MSGS off).
//
// Not thread-safe: one thread owns the port (status() copies are cheap; hand them to telemetry).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/CanPort.hpp"
#include "hal/linux/SocketCanTypes.hpp"

namespace auv::hal::linux_backend {

class SocketCanPort final : public CanPort {
 public:
  /// Upper bound of recvmsg() calls in one receive(): error or RTR frames beyond it are left for the
  /// next call, so a flood of error frames cannot stretch one tick.
  static constexpr std::uint32_t kMaxReadsPerReceive = 16U;
  /// How often the realtime→monotonic offset for receive timestamps is re-sampled [ns] (100 ms).
  static constexpr std::uint64_t kOffsetRefreshNs = 100'000'000U;

  /// Copies the configuration; does not touch the system. Call open() next.
  explicit SocketCanPort(const SocketCanConfig& config);
  ~SocketCanPort();
  SocketCanPort(SocketCanPort&&) = delete;
  SocketCanPort& operator=(SocketCanPort&&) = delete;

  /// Replaces the filters given in the configuration (hal::CanPort::configure); used at the next open.
  [[nodiscard]] bool configure(std::span<const CanIdFilter> filters) override;
  /// Opens and binds the socket (init time; not real-time). Failing is not final: service() keeps trying.
  [[nodiscard]] SocketCanOpenResult open();
  /// hal::CanPort::activate: open(); the outcome in detail is lastOpenResult().
  [[nodiscard]] bool activate() override { return open().ok(); }
  /// Closes the socket; send/receive return kError and service() stops reconnecting until open() again.
  void close();

  [[nodiscard]] IoResult send(const CanFrame& frame) override;
  [[nodiscard]] IoResult receive(CanFrame& frame) override;
  [[nodiscard]] CanPortStatus status() const override { return status_; }

  /// Link supervision and reconnect (see the file comment). `now_ns` is monotonic time, used only for
  /// rate limiting. Returns status().link_up afterwards.
  bool service(std::uint64_t now_ns) override;

  /// Wait until a frame (or a socket error) is pending or timeout_ns has passed (hal::CanPort). Blocking:
  /// for lock-step mode and tests, never for the free-running tight path. kCannotWait while closed.
  [[nodiscard]] WaitResult waitReadable(std::uint64_t timeout_ns) override;

  [[nodiscard]] const SocketCanDiagnostics& diagnostics() const { return diagnostics_; }
  /// Last open/reconnect outcome.
  [[nodiscard]] SocketCanOpenResult lastOpenResult() const { return last_open_; }
  /// File descriptor for epoll/poll-based waiting (-1 while closed). Do not read from it directly.
  [[nodiscard]] int nativeHandle() const { return fd_; }

 private:
  SocketCanOpenResult openSocket();
  void closeSocket();
  void markLinkDown(int sys_errno);
  void handleErrorFrame(std::uint32_t can_id, const std::uint8_t* data);
  std::uint64_t toMonotonicNs(std::uint64_t arrival_real_ns);

  std::array<char, kInterfaceNameCapacity> name_{};
  std::size_t name_length_ = 0U;
  std::array<CanIdFilter, kMaxCanFilters> filters_{};
  std::size_t filter_count_ = 0U;
  bool filters_overflow_ = false;
  bool enable_fd_ = true;
  bool receive_error_frames_ = true;
  std::uint64_t reconnect_interval_ns_ = kDefaultReconnectIntervalNs;
  std::uint32_t rx_buffer_bytes_ = 0U;
  std::uint32_t tx_buffer_bytes_ = 0U;

  int fd_ = -1;
  int ifindex_ = 0;
  bool wanted_open_ = false;  //!< open() was called and close() was not: service() may reconnect
  bool ever_opened_ = false;  //!< a later successful open counts as a reconnect
  bool attempted_ = false;    //!< last_attempt_ns_ is valid
  std::uint64_t last_attempt_ns_ = 0U;
  std::uint32_t last_drop_count_ = 0U;  //!< SO_RXQ_OVFL value last seen
  bool offset_valid_ = false;
  std::int64_t real_minus_mono_ns_ = 0;   //!< CLOCK_REALTIME − CLOCK_MONOTONIC [ns]
  std::uint64_t offset_sampled_ns_ = 0U;  //!< monotonic time of that sample [ns]
  std::uint64_t last_timestamp_ns_ = 0U;  //!< last receive time handed out [ns]
  CanPortStatus status_{};
  SocketCanDiagnostics diagnostics_{};
  SocketCanOpenResult last_open_{};
};

}  // namespace auv::hal::linux_backend
