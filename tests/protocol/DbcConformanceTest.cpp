// DbcConformanceTest.cpp — the codec against config/can/auv.dbc, the single source of truth
// (docs/protocol.md). The DBC is parsed here by an independent reader (DbcParser.hpp). Forward: frames built
// by the production encoders are decoded generically from the DBC signal table and compared with the message.
// Reverse: raw frames built generically from the DBC are decoded by the production decoders. Every DBC
// frame and signal is bound to a message field below, and every production frame exists in the DBC.
// GCC 12 with -O2 and -fsanitize=address (the asan preset) reports -Wmaybe-uninitialized inside libstdc++'s
// <regex> (std::function in regex_automaton.h, which DbcParser.hpp's std::regex instantiates): a false
// positive in the library, not in this file. Off for this translation unit only, before any header, since
// the diagnostic's location is the library header wherever it was first included.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "DbcParser.hpp"
#include "protocol/BusSchedule.hpp"

namespace auv::protocol {
namespace {

using test::Dbc;
using test::DbcMessage;
using test::DbcSignal;

const Dbc& dbc() {
  static const Dbc kDbc = [] {
    std::string err;
    auto d = Dbc::load(std::string(AUV_CONFIG_DIR) + "/can/auv.dbc", err);
    EXPECT_TRUE(d.has_value()) << err;
    return d.value_or(Dbc{});
  }();
  return kDbc;
}

template <typename Msg>
using Getter = std::function<double(const Msg&)>;

/// One DBC signal ↔ one message field. `periodic` marks angles compared modulo 2π.
template <typename Msg>
struct Field {
  std::string signal;
  Getter<Msg> get;
  bool periodic = false;
};

template <typename Codec>
struct Binding {
  std::vector<Field<typename Codec::Message>> fields;
  std::function<typename Codec::Message(std::mt19937&)> random;
};

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
std::uint32_t anyU32(std::mt19937& rng) {
  return static_cast<std::uint32_t>(rng());
}

Binding<EStopArmCodec> eStopBinding() {
  Binding<EStopArmCodec> b;
  b.fields = {{"Command", [](const EStopArmMsg& m) { return static_cast<double>(m.command); }}};
  b.random = [](std::mt19937& rng) {
    EStopArmMsg m;
    m.command = static_cast<OperatorCommand>(rng() % 3U);
    return m;
  };
  return b;
}

Binding<NavStateCodec> navBinding() {
  Binding<NavStateCodec> b;
  const char* eta[] = {"PosX", "PosY", "PosZ", "Roll", "Pitch", "Yaw"};
  const char* nu[] = {"VelU", "VelV", "VelW", "RateP", "RateQ", "RateR"};
  for (int i = 0; i < 6; ++i) {
    b.fields.push_back({eta[i], [i](const NavStateMsg& m) { return m.eta(i); }, i == 3 || i == 5});
    b.fields.push_back({nu[i], [i](const NavStateMsg& m) { return m.nu(i); }});
  }
  b.fields.push_back({"Tick", [](const NavStateMsg& m) { return static_cast<double>(m.tick); }});
  b.random = [](std::mt19937& rng) {
    NavStateMsg m;
    for (int i = 0; i < 3; ++i) {
      m.eta(i) = uniform(rng, -99'999.0, 99'999.0);
      m.nu(i) = uniform(rng, -49.9, 49.9);
      m.nu(3 + i) = uniform(rng, -19.9, 19.9);
    }
    m.eta(3) = uniform(rng, -20.0, 20.0);  // unwrapped on purpose: the encoder wraps roll and yaw
    m.eta(4) = uniform(rng, -1.57, 1.57);
    m.eta(5) = uniform(rng, -20.0, 20.0);
    m.tick = anyU32(rng);
    return m;
  };
  return b;
}

Binding<ThrusterCmdCodec> thrusterBinding() {
  Binding<ThrusterCmdCodec> b;
  for (int i = 0; i < 8; ++i) {
    b.fields.push_back({"Cmd" + std::to_string(i), [i](const ThrusterCmdMsg& m) { return m.command(i); }});
  }
  b.fields.push_back({"NavTick", [](const ThrusterCmdMsg& m) { return static_cast<double>(m.nav_tick); }});
  b.fields.push_back({"Readiness", [](const ThrusterCmdMsg& m) { return static_cast<double>(m.readiness); }});
  b.random = [](std::mt19937& rng) {
    ThrusterCmdMsg m;
    for (int i = 0; i < 8; ++i) {
      m.command(i) = uniform(rng, -1.0, 1.0);
    }
    m.nav_tick = anyU32(rng);
    m.readiness = static_cast<ThrusterReadiness>(rng() % 2U);
    return m;
  };
  return b;
}

Binding<EscFeedbackCodec> escBinding() {
  Binding<EscFeedbackCodec> b;
  for (int i = 0; i < 8; ++i) {
    b.fields.push_back(
        {"Thrust" + std::to_string(i), [i](const EscFeedbackMsg& m) { return m.thrust_N(i); }});
  }
  b.fields.push_back(
      {"FaultMask", [](const EscFeedbackMsg& m) { return static_cast<double>(m.fault_mask); }});
  b.random = [](std::mt19937& rng) {
    EscFeedbackMsg m;
    for (int i = 0; i < 8; ++i) {
      m.thrust_N(i) = uniform(rng, -3276.0, 3276.0);
    }
    m.fault_mask = static_cast<std::uint8_t>(rng());
    return m;
  };
  return b;
}

Binding<ControllerStatusCodec> statusBinding() {
  using M = ControllerStatusMsg;
  Binding<ControllerStatusCodec> b;
  b.fields = {
      {"State", [](const M& m) { return static_cast<double>(m.state); }},
      {"FaultFlags", [](const M& m) { return static_cast<double>(m.fault_flags); }},
      {"OverrunCount", [](const M& m) { return static_cast<double>(m.overrun_count); }},
      {"WorstStepTime", [](const M& m) { return static_cast<double>(m.worst_step_us); }},
      {"Tick", [](const M& m) { return static_cast<double>(m.tick); }},
      {"RxBadLength", [](const M& m) { return static_cast<double>(m.rx.bad_length); }},
      {"RxBadCrc", [](const M& m) { return static_cast<double>(m.rx.bad_crc); }},
      {"RxCounterJump", [](const M& m) { return static_cast<double>(m.rx.counter_jump); }},
      {"RxStale", [](const M& m) { return static_cast<double>(m.rx.stale); }},
      {"RxOutOfRange", [](const M& m) { return static_cast<double>(m.rx.out_of_range); }},
      {"RxUnknownId", [](const M& m) { return static_cast<double>(m.rx.unknown_id); }},
  };
  b.random = [](std::mt19937& rng) {
    M m;
    m.state = static_cast<ControllerState>(rng() % 4U);
    m.fault_flags = anyU32(rng);
    m.overrun_count = anyU32(rng);
    m.worst_step_us = anyU32(rng);
    m.tick = anyU32(rng);
    m.rx.bad_length = static_cast<std::uint16_t>(rng());
    m.rx.bad_crc = static_cast<std::uint16_t>(rng());
    m.rx.counter_jump = static_cast<std::uint16_t>(rng());
    m.rx.stale = static_cast<std::uint16_t>(rng());
    m.rx.out_of_range = static_cast<std::uint16_t>(rng());
    m.rx.unknown_id = static_cast<std::uint16_t>(rng());
    return m;
  };
  return b;
}

const DbcSignal& sig(const DbcMessage& m, const std::string& n) {
  static const DbcSignal kNone{};
  const DbcSignal* s = m.signal(n);
  EXPECT_NE(s, nullptr) << m.name << "." << n;
  return s != nullptr ? *s : kNone;
}

/// The binding names exactly the DBC's signals (apart from the E2E pair, checked separately).
template <typename Codec>
void expectCompleteBinding(const DbcMessage& m, const Binding<Codec>& b) {
  std::set<std::string> dbc_names;
  for (const DbcSignal& s : m.signals) {
    if (s.name != "Crc" && s.name != "AliveCounter") {
      dbc_names.insert(s.name);
    }
  }
  std::set<std::string> bound;
  for (const auto& f : b.fields) {
    bound.insert(f.signal);
  }
  EXPECT_EQ(dbc_names, bound) << m.name;
  ASSERT_NE(m.signal("Crc"), nullptr);
  ASSERT_NE(m.signal("AliveCounter"), nullptr);
  EXPECT_EQ(sig(m, "Crc").start, 0);
  EXPECT_EQ(sig(m, "Crc").length, 8);
  EXPECT_EQ(sig(m, "AliveCounter").start, 8);
  EXPECT_EQ(sig(m, "AliveCounter").length, 4);
}

/// Encode with production code, decode with the DBC.
template <typename Codec>
void expectForward(const DbcMessage& m, const Binding<Codec>& b, int cases) {
  std::mt19937 rng(1234U + Codec::kId);
  // Which payload bits belong to a signal; everything else must be sent as zero.
  std::vector<bool> used(static_cast<std::size_t>(m.length) * 8U, false);
  for (const DbcSignal& s : m.signals) {
    for (int k = 0; k < s.length; ++k) {
      used[static_cast<std::size_t>(s.start + k)] = true;
    }
  }
  for (int n = 0; n < cases; ++n) {
    const typename Codec::Message msg = b.random(rng);
    const auto counter = static_cast<std::uint8_t>(n % 16);
    hal::CanFrame f;
    ASSERT_EQ(Codec::encode(msg, counter, f), EncodeStatus::kOk);
    ASSERT_EQ(f.id, m.id);
    ASSERT_EQ(f.len, m.length);
    EXPECT_EQ(f.fd, m.frame_format == 14);
    EXPECT_FALSE(f.extended);
    EXPECT_EQ(test::dbcRawGet(f.data.data(), sig(m, "AliveCounter")), counter);
    EXPECT_EQ(test::dbcRawGet(f.data.data(), sig(m, "Crc")),
              test::referenceE2eCrc(f.id, f.data.data(), f.len));
    for (std::size_t bit = 0; bit < used.size(); ++bit) {
      if (!used[bit]) {
        ASSERT_EQ((static_cast<unsigned>(f.data[bit / 8U]) >> (bit % 8U)) & 1U, 0U)
            << m.name << " reserved bit " << bit;
      }
    }
    for (const auto& field : b.fields) {
      const DbcSignal& s = sig(m, field.signal);
      const double phys = test::dbcPhysical(test::dbcRawGet(f.data.data(), s), s);
      const double want = field.get(msg);
      const double err = field.periodic ? std::remainder(phys - want, 2.0 * std::numbers::pi) : phys - want;
      EXPECT_LE(std::abs(err), 0.5 * s.factor * (1.0 + 1e-9) + 1e-12) << m.name << "." << s.name;
      EXPECT_GE(phys, s.minimum) << m.name << "." << s.name;
      EXPECT_LE(phys, s.maximum) << m.name << "." << s.name;
    }
  }
}

/// Build raw frames from the DBC description, decode with production code.
template <typename Codec>
void expectReverse(const DbcMessage& m, const Binding<Codec>& b, int cases) {
  std::mt19937_64 rng(99U + Codec::kId);
  for (int n = 0; n < cases; ++n) {
    hal::CanFrame f;
    f.id = m.id;
    f.len = static_cast<std::uint8_t>(m.length);
    f.fd = m.frame_format == 14;
    std::vector<std::pair<std::string, double>> expected;
    for (const auto& field : b.fields) {
      const DbcSignal& s = sig(m, field.signal);
      // Mostly random, sometimes the range ends.
      std::int64_t raw = std::uniform_int_distribution<std::int64_t>(s.rawMin(), s.rawMax())(rng);
      if (n == 0) {
        raw = s.rawMin();
      } else if (n == 1) {
        raw = s.rawMax();
      }
      test::dbcRawSet(f.data.data(), s, raw);
      expected.emplace_back(field.signal, test::dbcPhysical(raw, s));
    }
    test::dbcRawSet(f.data.data(), sig(m, "AliveCounter"), n % 16);
    test::dbcRawSet(f.data.data(), sig(m, "Crc"), test::referenceE2eCrc(f.id, f.data.data(), f.len));
    typename Codec::Message out{};
    ASSERT_EQ(Codec::decode(f, out), DecodeStatus::kOk) << m.name << " case " << n;
    for (std::size_t i = 0; i < b.fields.size(); ++i) {
      EXPECT_DOUBLE_EQ(b.fields[i].get(out), expected[i].second) << m.name << "." << expected[i].first;
    }
    // One signal at a time just outside its DBC range (where the bit field can hold it) → rejected.
    for (const auto& field : b.fields) {
      const DbcSignal& s = sig(m, field.signal);
      for (const std::int64_t bad : {s.rawMax() + 1, s.rawMin() - 1}) {
        if (bad > s.fieldMax() || bad < s.fieldMin()) {
          continue;
        }
        hal::CanFrame g = f;
        test::dbcRawSet(g.data.data(), s, bad);
        test::dbcRawSet(g.data.data(), sig(m, "Crc"), test::referenceE2eCrc(g.id, g.data.data(), g.len));
        typename Codec::Message ignored{};
        EXPECT_EQ(Codec::decode(g, ignored), DecodeStatus::kOutOfRange)
            << m.name << "." << s.name << " raw " << bad;
      }
    }
  }
}

template <typename Codec>
void expectConforms(const Binding<Codec>& b) {
  const DbcMessage* m = dbc().message(Codec::kId);
  ASSERT_NE(m, nullptr) << "production frame 0x" << std::hex << Codec::kId << " missing in the DBC";
  EXPECT_EQ(m->length, Codec::kLength) << m->name;
  expectCompleteBinding(*m, b);
  expectForward(*m, b, 500);
  expectReverse(*m, b, 300);
}

TEST(DbcConformance, ParsesAndIsByteAlignedLittleEndian) {
  ASSERT_EQ(dbc().messages.size(), 5U);
  for (const DbcMessage& m : dbc().messages) {
    EXPECT_LT(m.id, 0x800U) << m.name << ": 11-bit identifiers only";
    EXPECT_FALSE(m.signals.empty());
    std::vector<int> owner(static_cast<std::size_t>(m.length) * 8U, 0);
    for (const DbcSignal& s : m.signals) {
      EXPECT_TRUE(s.little_endian) << m.name << "." << s.name;
      EXPECT_EQ(s.start % 8, 0) << m.name << "." << s.name << " not byte-aligned";
      EXPECT_TRUE(s.length % 8 == 0 || s.name == "AliveCounter") << m.name << "." << s.name;
      ASSERT_LE(s.start + s.length, m.length * 8) << m.name << "." << s.name << " beyond the frame";
      for (int k = 0; k < s.length; ++k) {
        EXPECT_EQ(owner[static_cast<std::size_t>(s.start + k)]++, 0)
            << m.name << "." << s.name << " overlaps";
      }
      EXPECT_LE(s.rawMax(), s.fieldMax()) << m.name << "." << s.name;
      EXPECT_GE(s.rawMin(), s.fieldMin()) << m.name << "." << s.name;
    }
  }
}

TEST(DbcConformance, ScheduleMatchesDbc) {
  std::set<std::uint32_t> dbc_ids;
  for (const DbcMessage& m : dbc().messages) {
    dbc_ids.insert(m.id);
  }
  std::set<std::uint32_t> prod_ids;
  for (const ScheduledFrame& f : kBusSchedule) {
    prod_ids.insert(f.id);
    const DbcMessage* m = dbc().message(f.id);
    ASSERT_NE(m, nullptr) << std::hex << f.id;
    EXPECT_EQ(m->length, f.len) << m->name;
    EXPECT_EQ(m->cycle_time_ms * 1000, static_cast<int>(f.period_us)) << m->name;
    EXPECT_EQ(m->frame_format, f.fd ? 14 : 0) << m->name;
  }
  EXPECT_EQ(dbc_ids, prod_ids);
  EXPECT_EQ(dbc().baudrate, static_cast<int>(kNominalBitrate_bps));
  EXPECT_EQ(dbc().baudrate_fd, static_cast<int>(kDataBitrate_bps));
}

TEST(DbcConformance, EStopHasTheHighestPriority) {
  for (const DbcMessage& m : dbc().messages) {
    if (m.id != EStopArmCodec::kId) {
      EXPECT_GT(m.id, EStopArmCodec::kId) << m.name;
    }
  }
}

TEST(DbcConformance, EnumTablesMatchProduction) {
  using Table = std::map<std::int64_t, std::string>;
  const DbcMessage* e = dbc().message(EStopArmCodec::kId);
  const DbcMessage* t = dbc().message(ThrusterCmdCodec::kId);
  const DbcMessage* s = dbc().message(ControllerStatusCodec::kId);
  ASSERT_TRUE(e != nullptr && t != nullptr && s != nullptr);
  EXPECT_EQ(e->value_tables.at("Command"), (Table{{static_cast<int>(OperatorCommand::kDisarm), "Disarm"},
                                                  {static_cast<int>(OperatorCommand::kArm), "Arm"},
                                                  {static_cast<int>(OperatorCommand::kEStop), "EStop"}}));
  EXPECT_EQ(t->value_tables.at("Readiness"),
            (Table{{static_cast<int>(ThrusterReadiness::kStandby), "Standby"},
                   {static_cast<int>(ThrusterReadiness::kEngaged), "Engaged"}}));
  EXPECT_EQ(s->value_tables.at("State"), (Table{{static_cast<int>(ControllerState::kBoot), "Boot"},
                                                {static_cast<int>(ControllerState::kDisarmed), "Disarmed"},
                                                {static_cast<int>(ControllerState::kArmed), "Armed"},
                                                {static_cast<int>(ControllerState::kFault), "Fault"}}));
}

TEST(DbcConformance, EStopArm) {
  expectConforms(eStopBinding());
}
TEST(DbcConformance, ThrusterCmd) {
  expectConforms(thrusterBinding());
}
TEST(DbcConformance, NavState) {
  expectConforms(navBinding());
}
TEST(DbcConformance, EscFeedback) {
  expectConforms(escBinding());
}
TEST(DbcConformance, ControllerStatus) {
  expectConforms(statusBinding());
}

}  // namespace
}  // namespace auv::protocol
