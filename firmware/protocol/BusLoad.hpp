// BusLoad.hpp — worst-case frame durations and bus load, for the schedule check (docs/protocol.md §6: < 50
// %). 11-bit identifiers only. Bit counts (ISO 11898-1:2015):
//  Classic CAN: SOF..CRC = 34 + 8n bits are dynamically stuffed, worst case one stuff bit per 4 bits
//  after the first 5: ⌊(34 + 8n − 1)/4⌋ (Davis, Burns, Bril, Lukkien 2007, Real-Time Systems 35:239);
//  plus CRC delimiter, ACK slot + delimiter, EOF 7, intermission 3 = 13 → 8 bytes: 135 bits.
//  CAN FD (BRS): nominal rate: SOF, ID 11, RRS, IDE, FDF, res, BRS = 17 bits + ≤ 4 stuff bits, and
//  ACK slot, ACK delimiter, EOF 7, intermission 3 = 12 bits. Data rate: ESI + DLC 4 + 8n data bits with
//  ≤ ⌈(5 + 8n)/4⌉ dynamic stuff bits, stuff count 4, CRC 17 (n ≤ 16) or 21 (n > 16) with fixed stuff bits
//  (one per 4 bits: 6 resp. 7), CRC delimiter 1. The bit-rate switch edges are counted at the slow rate
//  (conservative). All constexpr, O(1) per frame, O(frames) per schedule.
#pragma once

#include <cstdint>
#include <span>

namespace auv::protocol {

struct FdFrameBits {
  std::uint32_t nominal;  //!< bits sent at the arbitration (nominal) rate
  std::uint32_t data;     //!< bits sent at the data-phase rate
};

/// Worst-case length of a classic 11-bit data frame with `len` bytes (0–8), interframe space included [bit].
[[nodiscard]] constexpr std::uint32_t classicFrameBitsWorstCase(std::uint32_t len) {
  const std::uint32_t stuffed = 34U + 8U * len;
  return stuffed + (stuffed - 1U) / 4U + 13U;
}

/// Classic frame length without stuff bits (best case) [bit].
[[nodiscard]] constexpr std::uint32_t classicFrameBitsNoStuffing(std::uint32_t len) {
  return 47U + 8U * len;
}

/// Worst-case bit counts of an 11-bit CAN FD frame with bit-rate switch and `len` bytes (valid FD length).
[[nodiscard]] constexpr FdFrameBits fdFrameBitsWorstCase(std::uint32_t len) {
  constexpr std::uint32_t kArbitration = 17U;
  constexpr std::uint32_t kArbitrationStuff = (kArbitration - 1U) / 4U;  // 4
  constexpr std::uint32_t kTail = 12U;
  const std::uint32_t dynamic = 5U + 8U * len;  // ESI, DLC, data
  const std::uint32_t dynamic_stuff = (dynamic + 3U) / 4U;
  const std::uint32_t crc_bits = (len > 16U) ? 21U : 17U;
  const std::uint32_t fixed_stuff = (4U + crc_bits + 3U) / 4U;       // 6 for CRC17, 7 for CRC21
  const std::uint32_t crc_field = 4U + crc_bits + fixed_stuff + 1U;  // + CRC delimiter
  return FdFrameBits{kArbitration + kArbitrationStuff + kTail, dynamic + dynamic_stuff + crc_field};
}

/// Worst-case duration of one frame [ns]. Classic frames run wholly at the nominal rate.
[[nodiscard]] constexpr double frameTimeNs(std::uint32_t len, bool fd, std::uint32_t nominal_bps,
                                           std::uint32_t data_bps) {
  constexpr double kNsPerS = 1e9;
  if (!fd) {
    return static_cast<double>(classicFrameBitsWorstCase(len)) * kNsPerS / static_cast<double>(nominal_bps);
  }
  const FdFrameBits b = fdFrameBitsWorstCase(len);
  return static_cast<double>(b.nominal) * kNsPerS / static_cast<double>(nominal_bps) +
         static_cast<double>(b.data) * kNsPerS / static_cast<double>(data_bps);
}

/// One periodic frame of a schedule.
struct ScheduledFrame {
  std::uint32_t id;
  std::uint8_t len;  //!< [bytes]
  bool fd;
  std::uint32_t period_us;  //!< [µs]
};

/// Worst-case bus load of a periodic schedule, fraction of the bus time in [0, ∞). O(frames).
[[nodiscard]] constexpr double busLoad(std::span<const ScheduledFrame> schedule, std::uint32_t nominal_bps,
                                       std::uint32_t data_bps) {
  constexpr double kNsPerUs = 1e3;
  double load = 0.0;
  for (const ScheduledFrame& f : schedule) {
    load += frameTimeNs(f.len, f.fd, nominal_bps, data_bps) / (static_cast<double>(f.period_us) * kNsPerUs);
  }
  return load;
}

}  // namespace auv::protocol
