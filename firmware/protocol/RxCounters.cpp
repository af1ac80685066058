// RxCounters.cpp — saturating sum of receive counters (used for the ControllerStatus summary).
#include "protocol/RxCounters.hpp"

namespace auv::protocol {
namespace {

std::uint32_t satAdd(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t s = a + b;
  return (s < a) ? std::numeric_limits<std::uint32_t>::max() : s;
}

}  // namespace

RxCounters& RxCounters::operator+=(const RxCounters& o) {
  accepted = satAdd(accepted, o.accepted);
  bad_length = satAdd(bad_length, o.bad_length);
  bad_crc = satAdd(bad_crc, o.bad_crc);
  counter_jump = satAdd(counter_jump, o.counter_jump);
  stale = satAdd(stale, o.stale);
  out_of_range = satAdd(out_of_range, o.out_of_range);
  unknown_id = satAdd(unknown_id, o.unknown_id);
  return *this;
}

}  // namespace auv::protocol
