// RxChannel.hpp — receiver of one frame type: validates every frame (length, CRC, alive counter, value
// ranges), keeps the newest valid message with its receive time, and refuses to hand out data older than
// a configured timeout. Each reject kind is counted separately in RxCounters. Time is passed in.
//
// Rules (config/can/README.md, "Receive rules"):
//  - Checks in order: identifier → length → CRC → alive counter → value range. A frame failing the
//    length or CRC check leaves the counter state untouched (its counter cannot be trusted).
//  - Alive counter: the first frame after construction/reset() is accepted with any counter. After that
//    any delta other than +1 (mod 16) is a jump: the frame is REJECTED and counted, and the channel
//    re-synchronises on it, so the next consecutive frame is accepted. Rationale: delta 0 is a repeated
//    (possibly stuck) sender and a negative delta is reordering — neither may be used — and for lost
//    frames one extra rejected frame (1 ms at 1 kHz) is cheap next to the stale timeout.
//  - A range-rejected frame has a trustworthy counter (CRC passed), so it advances the counter state.
//  - Stale: latest(now) refuses data whose age now − t_rx exceeds the timeout (age 0 if now < t_rx).
// State: one message, one timestamp, one counter, RxCounters. All operations O(1) or O(len).
// Not thread-safe: one loop thread owns it.
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/E2eProtection.hpp"
#include "protocol/RxChannelBase.hpp"

namespace auv::protocol {

/// Codec: one of the *Codec structs (Message, kId, decode()).
template <typename Codec>
class RxChannel final : public RxChannelBase {
 public:
  using Message = typename Codec::Message;

  /// timeout_ns: the oldest data latest() still hands out [ns].
  explicit RxChannel(std::uint64_t timeout_ns) : timeout_ns_(timeout_ns) {}

  [[nodiscard]] std::uint32_t id() const override { return Codec::kId; }

  RxResult onFrame(const hal::CanFrame& frame, std::uint64_t now_ns) override {
    Message decoded{};
    const DecodeStatus st = Codec::decode(frame, decoded);
    switch (st) {
      case DecodeStatus::kWrongId:
        saturatingIncrement(counters_.unknown_id);
        return RxResult::kUnknownId;
      case DecodeStatus::kBadLength:
        saturatingIncrement(counters_.bad_length);
        return RxResult::kBadLength;
      case DecodeStatus::kBadCrc:
        saturatingIncrement(counters_.bad_crc);
        return RxResult::kBadCrc;
      case DecodeStatus::kOk:
      case DecodeStatus::kOutOfRange:
        break;
    }
    const std::uint8_t counter = e2eCounter(frame);
    const bool in_sequence =
        !have_counter_ || counter == static_cast<std::uint8_t>((last_counter_ + 1U) & kAliveCounterMask);
    have_counter_ = true;
    last_counter_ = counter;
    if (!in_sequence) {
      saturatingIncrement(counters_.counter_jump);
      return RxResult::kCounterJump;
    }
    if (st == DecodeStatus::kOutOfRange) {
      saturatingIncrement(counters_.out_of_range);
      return RxResult::kOutOfRange;
    }
    latest_ = decoded;
    rx_time_ns_ = now_ns;
    have_data_ = true;
    saturatingIncrement(counters_.accepted);
    return RxResult::kAccepted;
  }

  /// Copy the newest accepted message into `out` if it is not older than the timeout at `now_ns`.
  /// A stale read is counted (RxCounters::stale); `out` is written only on kFresh. O(1).
  Freshness latest(std::uint64_t now_ns, Message& out) {
    if (!have_data_) {
      return Freshness::kNoData;
    }
    if (ageNs(now_ns) > timeout_ns_) {
      saturatingIncrement(counters_.stale);
      return Freshness::kStale;
    }
    out = latest_;
    return Freshness::kFresh;
  }

  /// Age of the newest accepted message at `now_ns` [ns]; 0 when none or when now_ns < receive time.
  [[nodiscard]] std::uint64_t ageNs(std::uint64_t now_ns) const {
    return (have_data_ && now_ns > rx_time_ns_) ? now_ns - rx_time_ns_ : 0U;
  }

  [[nodiscard]] bool hasData() const { return have_data_; }
  [[nodiscard]] std::uint64_t timeoutNs() const { return timeout_ns_; }
  [[nodiscard]] const RxCounters& counters() const override { return counters_; }

  /// Forget data and counter sync (e.g. after re-arming); counters are kept. O(1).
  void reset() {
    have_data_ = false;
    have_counter_ = false;
  }

 private:
  std::uint64_t timeout_ns_;
  Message latest_{};
  std::uint64_t rx_time_ns_ = 0U;
  bool have_data_ = false;
  bool have_counter_ = false;
  std::uint8_t last_counter_ = 0U;
  RxCounters counters_{};
};

}  // namespace auv::protocol
