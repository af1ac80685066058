// InProcessPort.cpp — a hal::CanPort over an InProcessBus.
#include "hal/inproc/InProcessPort.hpp"

#include "hal/inproc/InProcessBus.hpp"

namespace auv::hal {

InProcessPort::~InProcessPort() {
  if (bus_ != nullptr) {
    bus_->detach(*this);
  }
}

IoResult InProcessPort::send(const CanFrame& frame) {
  if (bus_ == nullptr || !link_up_) {
    return IoResult::kError;
  }
  const IoResult r = bus_->transmit(*this, frame);
  if (r == IoResult::kWouldBlock) {
    ++tx_dropped_;
  }
  return r;
}

IoResult InProcessPort::receive(CanFrame& frame) {
  if (bus_ == nullptr || !link_up_) {
    return IoResult::kError;
  }
  return bus_->take(*this, frame);
}

bool InProcessPort::configure(std::span<const CanIdFilter> filters) {
  if (filters.size() > filters_.size()) {
    return false;
  }
  filter_count_ = filters.size();
  for (std::size_t i = 0U; i < filter_count_; ++i) {
    filters_[i] = filters[i];
  }
  return true;
}

bool InProcessPort::accepting(const CanFrame& frame) const {
  if (!link_up_) {
    return false;
  }
  if (filter_count_ == 0U) {
    return true;
  }
  for (std::size_t i = 0U; i < filter_count_; ++i) {
    if (accepts(filters_[i], frame.id, frame.extended)) {
      return true;
    }
  }
  return false;
}

std::size_t InProcessPort::pending() const {
  return bus_ == nullptr ? rx_.size() : bus_->pendingOf(*this);
}

WaitResult InProcessPort::waitReadable(std::uint64_t timeout_ns) {
  if (bus_ == nullptr || !link_up_) {
    return WaitResult::kCannotWait;
  }
  return bus_->waitFor(*this, timeout_ns);
}

CanPortStatus InProcessPort::status() const {
  CanPortStatus s{};
  s.link_up = bus_ != nullptr && link_up_;
  s.tx_dropped = tx_dropped_;
  return s;
}

}  // namespace auv::hal
