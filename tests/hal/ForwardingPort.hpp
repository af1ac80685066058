// ForwardingPort.hpp — test support: a hal::CanPort that forwards every call to another port, so a test can
// override one behaviour (a lossy wire, a controller that runs while the simulator waits) and keep the rest.
#pragma once

#include <cstdint>
#include <span>

#include "hal/CanPort.hpp"

namespace auv::test {

class ForwardingPort : public hal::CanPort {
 public:
  explicit ForwardingPort(hal::CanPort& inner) : inner_(&inner) {}

  [[nodiscard]] bool configure(std::span<const hal::CanIdFilter> filters) override {
    return inner_->configure(filters);
  }
  [[nodiscard]] bool activate() override { return inner_->activate(); }
  [[nodiscard]] hal::IoResult send(const hal::CanFrame& frame) override { return inner_->send(frame); }
  [[nodiscard]] hal::IoResult receive(hal::CanFrame& frame) override { return inner_->receive(frame); }
  [[nodiscard]] hal::CanPortStatus status() const override { return inner_->status(); }
  [[nodiscard]] hal::WaitResult waitReadable(std::uint64_t timeout_ns) override {
    return inner_->waitReadable(timeout_ns);
  }
  bool service(std::uint64_t now_ns) override { return inner_->service(now_ns); }

 protected:
  ~ForwardingPort() = default;
  [[nodiscard]] hal::CanPort& inner() { return *inner_; }

 private:
  hal::CanPort* inner_;
};

}  // namespace auv::test
