// InProcessBus.cpp — delivery and attachment of the in-process bus (semantics in the header).
#include "hal/inproc/InProcessBus.hpp"

#include <chrono>

namespace auv::hal {
namespace {

constexpr std::uint32_t kMaxStandardId = 0x7FFU;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;

/// Lengths a CAN FD DLC can express (ISO 11898-1: 0–8, 12, 16, 20, 24, 32, 48, 64).
bool validFdLength(std::uint8_t len) {
  return len <= kCanClassicMaxData || len == 12U || len == 16U || len == 20U || len == 24U || len == 32U ||
         len == 48U || len == 64U;
}

bool wellFormed(const CanFrame& f) {
  const bool id_ok = f.extended ? f.id <= kMaxExtendedId : f.id <= kMaxStandardId;
  const bool len_ok = f.fd ? validFdLength(f.len) : f.len <= kCanClassicMaxData;
  return id_ok && len_ok;
}

}  // namespace

InProcessBus::~InProcessBus() {
  for (std::size_t i = 0U; i < count_; ++i) {
    ports_[i]->bus_ = nullptr;
    ports_[i]->rx_.clear();
  }
  count_ = 0U;
}

bool InProcessBus::attach(InProcessPort& port) {
  if (port.bus_ != nullptr || count_ >= kInProcessMaxPorts) {
    return false;
  }
  ports_[count_] = &port;
  ++count_;
  port.bus_ = this;
  return true;
}

void InProcessBus::detach(InProcessPort& port) {
  for (std::size_t i = 0U; i < count_; ++i) {
    if (ports_[i] == &port) {
      for (std::size_t j = i + 1U; j < count_; ++j) {
        ports_[j - 1U] = ports_[j];
      }
      --count_;
      ports_[count_] = nullptr;
      port.bus_ = nullptr;
      port.rx_.clear();
      return;
    }
  }
}

IoResult InProcessBus::transmit(InProcessPort& from, const CanFrame& frame) {
  if (threading_ == BusThreading::kSingle) {
    return transmitLocked(from, frame);
  }
  IoResult r = IoResult::kOk;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    r = transmitLocked(from, frame);
  }
  if (r == IoResult::kOk) {
    frames_.notify_all();
  }
  return r;
}

IoResult InProcessBus::take(InProcessPort& port, CanFrame& frame) {
  if (threading_ == BusThreading::kSingle) {
    return port.rx_.pop(frame) ? IoResult::kOk : IoResult::kWouldBlock;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  return port.rx_.pop(frame) ? IoResult::kOk : IoResult::kWouldBlock;
}

std::size_t InProcessBus::pendingOf(const InProcessPort& port) {
  if (threading_ == BusThreading::kSingle) {
    return port.rx_.size();
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  return port.rx_.size();
}

WaitResult InProcessBus::waitFor(InProcessPort& port, std::uint64_t timeout_ns) {
  if (threading_ == BusThreading::kSingle) {
    // Nobody else can deliver while this thread waits: answer at once.
    return port.rx_.size() > 0U ? WaitResult::kReadable : WaitResult::kTimeout;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  const bool any =
      frames_.wait_for(lock, std::chrono::nanoseconds(timeout_ns), [&port] { return port.rx_.size() > 0U; });
  return any ? WaitResult::kReadable : WaitResult::kTimeout;
}

IoResult InProcessBus::transmitLocked(InProcessPort& from, const CanFrame& frame) {
  if (!wellFormed(frame)) {
    return IoResult::kError;  // a real controller rejects this frame too (SocketCAN: EINVAL)
  }
  // Pass 1: every receiver must have room, or nobody gets the frame.
  for (std::size_t i = 0U; i < count_; ++i) {
    InProcessPort* p = ports_[i];
    const bool receives = (p != &from || from.receive_own_) && p->accepting(frame);
    if (receives && p->rx_.full()) {
      return IoResult::kWouldBlock;
    }
  }
  CanFrame stamped = frame;
  stamped.timestamp_ns = now_ns_;
  for (std::size_t i = 0U; i < count_; ++i) {
    InProcessPort* p = ports_[i];
    if ((p != &from || from.receive_own_) && p->accepting(frame)) {
      const bool pushed = p->rx_.push(stamped);
      static_cast<void>(pushed);  // room was checked in pass 1
    }
  }
  ++frames_sent_;
  return IoResult::kOk;
}

}  // namespace auv::hal
