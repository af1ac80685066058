// CsvLine.hpp — one CSV row being formatted: comma-separated fields in a fixed buffer, numbers as shortest
// round-trip decimals (std::to_chars), so a value read back is bit-identical and two runs that computed the
// same numbers write the same bytes. The one formatter of every CSV the project compares byte for byte:
// the firmware telemetry (TelemetryCsv), the plant file (sim_host PlantCsv) and the offline run file
// (RunRecorder). No allocation; a row longer than the buffer is cut (kBytes covers the widest row ×2).
#pragma once

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>

namespace auv::telemetry {

class CsvLine {
 public:
  static constexpr std::size_t kBytes =
      4096U;  //!< [byte] widest row today ≈ 1.5 kB (RunRecorder, 8 thrusters)

  void clear() { len_ = 0U; }
  void put(double v) { put_number(v); }
  void put(std::uint64_t v) { put_number(v); }
  /// Terminates the row with '\n' and writes it; false on a short write.
  bool writeTo(std::FILE* file) {
    buf_[len_++] = '\n';
    return std::fwrite(buf_, 1U, len_, file) == len_;
  }

 private:
  template <typename T>
  void put_number(T v) {
    if (len_ != 0U) {
      buf_[len_++] = ',';
    }
    const std::to_chars_result r = std::to_chars(buf_ + len_, buf_ + kBytes - 2U, v);
    len_ = static_cast<std::size_t>(r.ptr - buf_);
  }

  char buf_[kBytes]{};
  std::size_t len_ = 0U;
};

}  // namespace auv::telemetry
