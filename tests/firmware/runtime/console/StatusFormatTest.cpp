// StatusFormatTest.cpp — ControllerStatus as the console prints it: state names (the DBC VAL_ table), every
// named fault bit by its name in app/SupervisorState.hpp and core/Status.hpp, unnamed bits, and the three
// forms (text, key=value, JSON) carrying every field of the frame.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

#include "app/SupervisorState.hpp"
#include "core/Status.hpp"
#include "runtime/console/StatusFormat.hpp"

namespace auv::console {
namespace {

protocol::ControllerStatusMsg sample() {
  protocol::ControllerStatusMsg m;
  m.state = protocol::ControllerState::kFault;
  m.fault_flags = app::kReasonEStop | app::kReasonNavStale | core::kFaultNoThrusters;
  m.overrun_count = 7U;
  m.worst_step_us = 123U;
  m.tick = 45'670U;
  m.rx.bad_length = 1U;
  m.rx.bad_crc = 2U;
  m.rx.counter_jump = 3U;
  m.rx.stale = 4U;
  m.rx.out_of_range = 5U;
  m.rx.unknown_id = 65'535U;
  return m;
}

std::map<std::string, std::string> parseKv(const std::string& text) {
  std::map<std::string, std::string> kv;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    EXPECT_NE(eq, std::string::npos) << line;
    kv[line.substr(0, eq)] = line.substr(eq + 1U);
  }
  return kv;
}

TEST(console_StatusFormat, StateNamesAreTheDbcValueTable) {
  EXPECT_EQ(stateName(protocol::ControllerState::kBoot), "boot");
  EXPECT_EQ(stateName(protocol::ControllerState::kDisarmed), "disarmed");
  EXPECT_EQ(stateName(protocol::ControllerState::kArmed), "armed");
  EXPECT_EQ(stateName(protocol::ControllerState::kFault), "fault");
}

TEST(console_StatusFormat, EveryNamedBitHasItsEnumeratorsNameAndAMeaning) {
  const std::map<std::uint32_t, std::string> named{
      {core::kFaultNonFiniteInput, "core:NonFiniteInput"},
      {core::kFaultNonFiniteOutput, "core:NonFiniteOutput"},
      {core::kFaultWeightNorm, "core:WeightNorm"},
      {core::kFaultAllocationInfeasible, "core:AllocationInfeasible"},
      {core::kFaultNoThrusters, "core:NoThrusters"},
      {app::kReasonNavStale, "NavStale"},
      {app::kReasonNavInvalid, "NavInvalid"},
      {app::kReasonEStop, "EStop"},
      {app::kReasonNonFiniteOutput, "NonFiniteOutput"},
      {app::kReasonCoreFault, "CoreFault"},
      {app::kReasonLoopStall, "LoopStall"},
      {app::kReasonConfig, "Config"},
      {app::kReasonEnvelope, "Envelope"},
  };
  for (unsigned bit = 0U; bit < 32U; ++bit) {
    const auto it = named.find(1U << bit);
    if (it != named.end()) {
      EXPECT_EQ(faultName(bit), it->second) << "bit " << bit;
      EXPECT_FALSE(faultMeaning(bit).empty()) << "bit " << bit;
    } else {
      EXPECT_EQ(faultName(bit), "bit" + std::to_string(bit));
      EXPECT_TRUE(faultMeaning(bit).empty());
    }
  }
}

TEST(console_StatusFormat, FaultListNamesEverySetBitLowestFirst) {
  EXPECT_EQ(faultList(0U), "none");
  EXPECT_EQ(faultList(app::kReasonEStop), "EStop");
  EXPECT_EQ(faultList(app::kReasonEStop | app::kReasonNavStale | core::kFaultNoThrusters | (1U << 31)),
            "core:NoThrusters,NavStale,EStop,bit31");
}

TEST(console_StatusFormat, KeyValueCarriesEveryField) {
  const auto kv = parseKv(formatStatus(sample(), StatusFormat::kKeyValue));
  EXPECT_EQ(kv.at("state"), "fault");
  EXPECT_EQ(kv.at("fault_flags"), std::to_string(sample().fault_flags));
  EXPECT_EQ(kv.at("faults"), "core:NoThrusters,NavStale,EStop");
  EXPECT_EQ(kv.at("overruns"), "7");
  EXPECT_EQ(kv.at("worst_step_us"), "123");
  EXPECT_EQ(kv.at("tick"), "45670");
  EXPECT_EQ(kv.at("rx_bad_length"), "1");
  EXPECT_EQ(kv.at("rx_bad_crc"), "2");
  EXPECT_EQ(kv.at("rx_counter_jump"), "3");
  EXPECT_EQ(kv.at("rx_stale"), "4");
  EXPECT_EQ(kv.at("rx_out_of_range"), "5");
  EXPECT_EQ(kv.at("rx_unknown_id"), "65535");
  EXPECT_EQ(kv.at("rx_rejects"), "65550");
  EXPECT_EQ(kv.size(), 13U);
}

TEST(console_StatusFormat, JsonIsOneObjectWithEveryField) {
  const std::string j = formatStatus(sample(), StatusFormat::kJson);
  EXPECT_EQ(
      j, "{\"state\":\"fault\",\"fault_flags\":" + std::to_string(sample().fault_flags) +
             ",\"faults\":[\"core:NoThrusters\",\"NavStale\",\"EStop\"],\"overruns\":7,\"worst_step_us\":123,"
             "\"tick\":45670,\"rx\":{\"bad_length\":1,\"bad_crc\":2,\"counter_jump\":3,\"stale\":4,"
             "\"out_of_range\":5,\"unknown_id\":65535},\"rx_rejects\":65550}\n");
  protocol::ControllerStatusMsg healthy;
  EXPECT_NE(formatStatus(healthy, StatusFormat::kJson).find("\"faults\":[]"), std::string::npos);
}

TEST(console_StatusFormat, TextNamesTheFaultsWithTheirMeaningAndTheUnits) {
  const std::string t = formatStatus(sample(), StatusFormat::kText);
  EXPECT_NE(t.find("state           fault\n"), std::string::npos) << t;
  EXPECT_NE(t.find("EStop (operator emergency stop"), std::string::npos) << t;
  EXPECT_NE(t.find("core:NoThrusters ("), std::string::npos) << t;
  EXPECT_NE(t.find("worst step      123 µs"), std::string::npos) << t;
  EXPECT_NE(t.find("tick            45670"), std::string::npos) << t;
  EXPECT_NE(t.find("bad_crc=2"), std::string::npos) << t;
  protocol::ControllerStatusMsg healthy;
  healthy.state = protocol::ControllerState::kArmed;
  EXPECT_NE(formatStatus(healthy, StatusFormat::kText).find("faults          none\n"), std::string::npos);
}

TEST(console_StatusFormat, TheOneLineFormHasStateFaultsTimingAndRejects) {
  EXPECT_EQ(
      statusLine(sample()),
      "fault faults=core:NoThrusters,NavStale,EStop overruns=7 worst_step=123us tick=45670 "
      "rx_rejects=65550(bad_length=1,bad_crc=2,counter_jump=3,stale=4,out_of_range=5,unknown_id=65535)");
  EXPECT_EQ(rejectList(protocol::RxRejectSummary{}), "none");
}

}  // namespace
}  // namespace auv::console
