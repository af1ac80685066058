// Crc8J1850.hpp — CRC-8/SAE-J1850, the checksum of AUTOSAR E2E profile 1, used by every frame in
// config/can/auv.dbc. Parameters (SAE J1850; AUTOSAR SWS CRC Library §7.2.1): width 8, poly 0x1D,
// init 0xFF, no reflection, xor-out 0xFF, check("123456789") = 0x4B.
// The bitwise definition (8 shifts per byte) builds a 256-byte table at compile time; the byte update is one
// lookup (an 8-bit non-reflected CRC: update(r, b) = table[r ^ b]). The bitwise form cost ~1 µs per tick of
// the 1 kHz loop (a 64-byte NavState and a 24-byte ThrusterCmd, each encoded and decoded; PlantBench); the
// table costs 256 bytes of flash. A byte range is fed four bytes per step through three more tables (the
// register after a byte and 1, 2, 3 zero bytes; the CRC is linear, so the four lookups XOR together): the
// chain of dependent lookups, which bounds the time per byte, is then a quarter as long, for 768 more
// bytes of flash. Same register values as byte by byte. Everything stays constexpr so tests can evaluate
// it at compile time.
// Incremental (init/update/finish) so the Data ID bytes and the frame payload can be fed without building a
// joined buffer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace auv::protocol {

inline constexpr std::uint8_t kCrc8J1850Poly = 0x1DU;  //!< x^8 + x^4 + x^3 + x^2 + 1
inline constexpr std::uint8_t kCrc8J1850Init = 0xFFU;
inline constexpr std::uint8_t kCrc8J1850XorOut = 0xFFU;

/// Register value before the first byte. O(1).
[[nodiscard]] constexpr std::uint8_t crc8J1850Init() {
  return kCrc8J1850Init;
}

/// Feed one byte into the register (MSB first, no reflection), bit by bit: the definition. O(1): 8
/// iterations.
[[nodiscard]] constexpr std::uint8_t crc8J1850UpdateBitwise(std::uint8_t reg, std::uint8_t byte) {
  std::uint8_t r = static_cast<std::uint8_t>(reg ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    const bool msb = (r & 0x80U) != 0U;
    r = static_cast<std::uint8_t>(r << 1U);
    if (msb) {
      r = static_cast<std::uint8_t>(r ^ kCrc8J1850Poly);
    }
  }
  return r;
}

/// crc8J1850UpdateBitwise(0, i) for every byte value i, built at compile time.
inline constexpr std::array<std::uint8_t, 256> kCrc8J1850Table = [] {
  std::array<std::uint8_t, 256> t{};
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = crc8J1850UpdateBitwise(0U, static_cast<std::uint8_t>(i));
  }
  return t;
}();

/// Feed one byte into the register. O(1): one table lookup, equal to crc8J1850UpdateBitwise.
[[nodiscard]] constexpr std::uint8_t crc8J1850Update(std::uint8_t reg, std::uint8_t byte) {
  return kCrc8J1850Table[static_cast<std::uint8_t>(reg ^ byte)];
}

/// kCrc8J1850Slices[k][i]: the register after byte i is fed into register 0 followed by k zero bytes
/// (kCrc8J1850Slices[0] is kCrc8J1850Table; feeding a zero byte into r gives table[r]).
inline constexpr std::array<std::array<std::uint8_t, 256>, 4> kCrc8J1850Slices = [] {
  std::array<std::array<std::uint8_t, 256>, 4> s{};
  s[0] = kCrc8J1850Table;
  for (std::size_t k = 1; k < s.size(); ++k) {
    for (std::size_t i = 0; i < 256U; ++i) {
      s[k][i] = kCrc8J1850Table[s[k - 1][i]];
    }
  }
  return s;
}();

/// Feed four bytes: equal to four single-byte updates, b0 first. Only the first lookup depends on `reg`.
/// O(1).
[[nodiscard]] constexpr std::uint8_t crc8J1850Update4(std::uint8_t reg, std::uint8_t b0, std::uint8_t b1,
                                                      std::uint8_t b2, std::uint8_t b3) {
  return static_cast<std::uint8_t>(kCrc8J1850Slices[3][static_cast<std::uint8_t>(reg ^ b0)] ^
                                   kCrc8J1850Slices[2][b1] ^ kCrc8J1850Slices[1][b2] ^
                                   kCrc8J1850Slices[0][b3]);
}

/// Feed a byte range, four bytes per step (crc8J1850Update4), then the rest byte by byte. O(len).
[[nodiscard]] constexpr std::uint8_t crc8J1850Update(std::uint8_t reg, std::span<const std::uint8_t> bytes) {
  std::size_t i = 0U;
  for (; i + 4U <= bytes.size(); i += 4U) {
    reg = crc8J1850Update4(reg, bytes[i], bytes[i + 1U], bytes[i + 2U], bytes[i + 3U]);
  }
  for (; i < bytes.size(); ++i) {
    reg = crc8J1850Update(reg, bytes[i]);
  }
  return reg;
}

/// Final value from the register. O(1).
[[nodiscard]] constexpr std::uint8_t crc8J1850Finish(std::uint8_t reg) {
  return static_cast<std::uint8_t>(reg ^ kCrc8J1850XorOut);
}

/// One-shot CRC-8/SAE-J1850 of a byte range. O(len).
[[nodiscard]] constexpr std::uint8_t crc8J1850(std::span<const std::uint8_t> bytes) {
  return crc8J1850Finish(crc8J1850Update(crc8J1850Init(), bytes));
}

}  // namespace auv::protocol
