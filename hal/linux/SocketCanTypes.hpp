// SocketCanTypes.hpp — plain data for SocketCanPort: its configuration, receive filters, open errors and
// backend-specific diagnostics. Kept free of Linux headers so the application can fill a config from TOML
// without pulling SocketCAN into its translation units.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/CanFilter.hpp"

namespace auv::hal::linux_backend {

/// Most CAN_RAW_FILTER entries one port takes (the kernel allows 512; we need a handful per node).
inline constexpr std::size_t kMaxCanFilters = 32U;
/// Longest interface name including the terminating NUL (IFNAMSIZ on Linux).
inline constexpr std::size_t kInterfaceNameCapacity = 16U;
/// Default minimum time between two reconnect attempts [ns] (100 ms: ten tries a second is plenty
/// for a cable or adapter coming back and costs nothing measurable).
inline constexpr std::uint64_t kDefaultReconnectIntervalNs = 100'000'000U;

/// The backend-neutral acceptance filter (hal/CanFilter.hpp).
using CanIdFilter = hal::CanIdFilter;

struct SocketCanConfig {
  std::string_view interface_name;       //!< e.g. "can0", "vcan0"; copied by the SocketCanPort constructor
  std::span<const CanIdFilter> filters;  //!< copied; empty = receive every data frame
  bool enable_fd = true;                 //!< use CAN FD when the interface MTU is CANFD_MTU (72)
  bool receive_error_frames = true;      //!< subscribe to bus-off / controller / protocol error frames
  std::uint64_t reconnect_interval_ns = kDefaultReconnectIntervalNs;
  std::uint32_t rx_buffer_bytes = 0U;  //!< SO_RCVBUF; 0 = kernel default
  /// SO_SNDBUF; 0 = kernel default. A small send buffer bounds how many frames can wait in the kernel
  /// (a stale thruster command must be dropped, not sent late); the kernel enforces a minimum of ~4.6 kB.
  std::uint32_t tx_buffer_bytes = 0U;
};

enum class SocketCanOpenError : std::uint8_t {
  kNone = 0,
  kInvalidName,      //!< empty or longer than 15 characters
  kTooManyFilters,   //!< more than kMaxCanFilters
  kNoCanSupport,     //!< socket(PF_CAN) refused: the kernel has no CAN (EAFNOSUPPORT) or can-raw
  kNoSuchInterface,  //!< no interface with that name
  kNotCanInterface,  //!< the interface exists but its MTU is neither CAN_MTU nor CANFD_MTU
  kInterfaceDown,    //!< exists but is administratively down (IFF_UP clear)
  kSocketOption,     //!< a setsockopt failed (see sys_errno)
  kBind,             //!< bind() failed (see sys_errno)
};

struct SocketCanOpenResult {
  SocketCanOpenError error = SocketCanOpenError::kNone;
  int sys_errno = 0;  //!< errno of the failing call, 0 when not a system call failure
  [[nodiscard]] bool ok() const { return error == SocketCanOpenError::kNone; }
};

/// Human-readable name of an open error (static string).
[[nodiscard]] const char* toString(SocketCanOpenError error);

/// Counters beyond hal::CanPortStatus, for diagnostics and tests.
struct SocketCanDiagnostics {
  std::uint32_t tx_invalid =
      0U;  //!< frames refused before the kernel (bad length / id, FD on a classic port)
  std::uint32_t rx_ignored = 0U;       //!< RTR or malformed reads discarded
  std::uint32_t rx_socket_drops = 0U;  //!< frames the kernel dropped because our receive queue was full
  std::uint32_t reconnect_attempts =
      0U;                   //!< re-open attempts (successful ones are CanPortStatus::reconnects)
  int last_errno = 0;       //!< errno of the last failed system call
  bool fd_enabled = false;  //!< CAN FD frames can be sent and received
};

}  // namespace auv::hal::linux_backend
