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
  return rx_.pop(frame) ? IoResult::kOk : IoResult::kWouldBlock;
}

CanPortStatus InProcessPort::status() const {
  CanPortStatus s{};
  s.link_up = bus_ != nullptr && link_up_;
  s.tx_dropped = tx_dropped_;
  return s;
}

}  // namespace auv::hal
