// FuzzSupport.hpp — what the fuzz targets of tests/fuzz share (docs/fuzzing.md): a check that aborts with a
// message (libFuzzer saves the input as a crash; the replay program fails), a reader that turns the fuzzer's
// bytes into values without ever running past the end, and an independent model of the receive rules of
// docs/protocol.md §5 that the targets compare the firmware's receive path against.
// Test code only: not part of any firmware image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/RxResult.hpp"

namespace auv::fuzz {

/// Report a violated property and abort (libFuzzer records the input as a crash artifact).
[[noreturn]] inline void fail(const char* file, int line, const char* condition, const char* what) {
  std::fprintf(stderr, "\nFUZZ CHECK FAILED at %s:%d: %s\n  condition: %s\n", file, line, what, condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace auv::fuzz

/// Check a property that must hold for every input; `what` says which rule it is.
#define AUV_FUZZ_CHECK(condition, what)                          \
  do {                                                           \
    if (!(condition)) {                                          \
      ::auv::fuzz::fail(__FILE__, __LINE__, #condition, (what)); \
    }                                                            \
  } while (false)

namespace auv::fuzz {

/// Consumes the fuzzer's input front to back. Past the end every read returns 0 (and empty() is true), so a
/// target never reads out of bounds and a short input is simply a short run. O(1) per read.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const { return pos_ >= size_; }
  [[nodiscard]] std::size_t remaining() const { return empty() ? 0U : size_ - pos_; }

  std::uint8_t u8() { return empty() ? std::uint8_t{0} : data_[pos_++]; }
  // Little-endian; each part read in its own statement (the order of operands is unspecified).
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    const std::uint16_t hi = u8();
    return static_cast<std::uint16_t>(lo | (hi << 8U));
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    const std::uint32_t hi = u16();
    return lo | (hi << 16U);
  }
  std::uint64_t u64() {
    const std::uint64_t lo = u32();
    const std::uint64_t hi = u32();
    return lo | (hi << 32U);
  }
  std::int32_t i32() {
    const std::uint32_t u = u32();
    std::int32_t v = 0;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  /// Any bit pattern, NaN and ±∞ included.
  double f64() {
    const std::uint64_t u = u64();
    double v = 0.0;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
  /// Copy up to n bytes into out (zeros past the end).
  void bytes(std::uint8_t* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = u8();
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0U;
};

/// CRC-8/SAE-J1850 written out bit by bit from its definition (poly 0x1D, init 0xFF, xor-out 0xFF) over the
/// Data ID and payload bytes 1 … len−1 (docs/protocol.md §4), independent of protocol/Crc8J1850.hpp's table.
[[nodiscard]] inline std::uint8_t modelCrc(const hal::CanFrame& f) {
  auto feed = [](std::uint8_t reg, std::uint8_t byte) {
    reg = static_cast<std::uint8_t>(reg ^ byte);
    for (int bit = 0; bit < 8; ++bit) {
      const unsigned shifted = static_cast<unsigned>(reg) << 1U;
      reg = static_cast<std::uint8_t>((reg & 0x80U) != 0U ? shifted ^ 0x1DU : shifted);
    }
    return reg;
  };
  std::uint8_t reg = 0xFFU;
  reg = feed(reg, static_cast<std::uint8_t>(f.id & 0xFFU));
  reg = feed(reg, static_cast<std::uint8_t>((f.id >> 8U) & 0xFFU));
  for (std::size_t i = 1U; i < f.len && i < hal::kCanFdMaxData; ++i) {
    reg = feed(reg, f.data[i]);
  }
  return static_cast<std::uint8_t>(reg ^ 0xFFU);
}

/// Seal a frame as a sender would: byte 0 = the CRC of the rest (model CRC). O(len).
inline void seal(hal::CanFrame& f) {
  f.data[0] = modelCrc(f);
}

/// The receive rules of docs/protocol.md §5 for one identifier, written from the document and not from
/// protocol/RxChannel.hpp: identifier → length → CRC → alive counter (first frame any value, then +1 mod 16;
/// length and CRC failures leave the counter alone, a jump re-synchronises) → range. The range verdict is
/// the codec's (`decode_status`, checked on its own by fuzz_frames); everything else is the model's.
struct ModelRx {
  /// The verdict in the firmware's vocabulary (protocol/RxResult.hpp), so the two compare directly.
  using Verdict = protocol::RxResult;

  std::uint32_t id = 0U;
  std::uint8_t length = 0U;
  bool have_counter = false;
  std::uint8_t last_counter = 0U;

  Verdict offer(const hal::CanFrame& f, protocol::DecodeStatus decode_status) {
    if (f.extended || f.id != id) {
      return Verdict::kUnknownId;
    }
    if (f.len != length) {
      return Verdict::kBadLength;
    }
    if (f.data[0] != modelCrc(f)) {
      return Verdict::kBadCrc;
    }
    const auto counter = static_cast<std::uint8_t>(f.data[1] & 0x0FU);
    const bool in_sequence = !have_counter || counter == ((last_counter + 1U) & 0x0FU);
    have_counter = true;
    last_counter = counter;
    if (!in_sequence) {
      return Verdict::kCounterJump;
    }
    return decode_status == protocol::DecodeStatus::kOutOfRange ? Verdict::kOutOfRange : Verdict::kAccepted;
  }
};

}  // namespace auv::fuzz
