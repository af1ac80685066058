// ByteOrder.hpp — explicit little-endian (Intel) field access on a CAN payload. Every multi-byte
// signal of config/can/auv.dbc is byte-aligned little-endian; these helpers are the only place that
// knows the byte order, so the codec never memcpy's structs or type-puns (host-endianness independent).
// Signed values go through the C++20 modular conversion between intN_t and uintN_t (well defined).
// Offsets are compile-time constants of the codecs; callers keep `at + width <= kCanFdMaxData`.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/CanFrame.hpp"

namespace auv::protocol {

using Payload = std::array<std::uint8_t, hal::kCanFdMaxData>;

constexpr void putU16Le(Payload& d, std::size_t at, std::uint16_t v) {
  d[at] = static_cast<std::uint8_t>(v & 0xFFU);
  d[at + 1U] = static_cast<std::uint8_t>((v >> 8U) & 0xFFU);
}

constexpr void putU32Le(Payload& d, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0U; i < 4U; ++i) {
    d[at + i] = static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU);
  }
}

constexpr void putI16Le(Payload& d, std::size_t at, std::int16_t v) {
  putU16Le(d, at, static_cast<std::uint16_t>(v));
}

constexpr void putI32Le(Payload& d, std::size_t at, std::int32_t v) {
  putU32Le(d, at, static_cast<std::uint32_t>(v));
}

[[nodiscard]] constexpr std::uint16_t getU16Le(const Payload& d, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned>(d[at]) | (static_cast<unsigned>(d[at + 1U]) << 8U));
}

[[nodiscard]] constexpr std::uint32_t getU32Le(const Payload& d, std::size_t at) {
  std::uint32_t v = 0U;
  for (std::size_t i = 0U; i < 4U; ++i) {
    v |= static_cast<std::uint32_t>(d[at + i]) << (8U * i);
  }
  return v;
}

[[nodiscard]] constexpr std::int16_t getI16Le(const Payload& d, std::size_t at) {
  return static_cast<std::int16_t>(getU16Le(d, at));
}

[[nodiscard]] constexpr std::int32_t getI32Le(const Payload& d, std::size_t at) {
  return static_cast<std::int32_t>(getU32Le(d, at));
}

}  // namespace auv::protocol
