// MakeCorpus.cpp — writes the seed corpus of fuzz_frames and fuzz_node (tests/fuzz/corpus/, docs/fuzzing.md
// §4) from the real codecs: frames a navigation source, the operator console, the ESCs and the controller
// send (NavState of a vehicle moving as in the paper's square wave, EStopArm Disarm / Arm / EStop,
// EscFeedback with and without a fault, ThrusterCmd, ControllerStatus, a DroneCAN esc.Status transfer), and
// for fuzz_node the action sequences of the scenarios the supervisor's rules are about (boot, arm edge,
// e-stop, re-arm, stale and invalid navigation, a stalled loop, an ESC fault, the vehicle envelope), in both
// timing modes. fuzz_config's seeds are copies of config/**/*.toml. Run once when the input format of a
// target changes: `<build>/tests/fuzz/fuzz_make_corpus tests/fuzz/corpus` (target fuzz_make_corpus, not
// built by default). The files are committed; the generator is not needed to replay them.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "protocol/AliveCounter.hpp"
#include "protocol/ControllerStatusCodec.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/ThrusterCmdCodec.hpp"
#include "protocol/dronecan/EscMessages.hpp"

namespace {

namespace fs = std::filesystem;
namespace p = auv::protocol;

using Bytes = std::vector<std::uint8_t>;

void put32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
}

void write(const fs::path& dir, const std::string& name, const Bytes& b) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  std::printf("%s/%s: %zu bytes\n", dir.string().c_str(), name.c_str(), b.size());
}

/// The paper's square wave, roughly: the vehicle at time t [s] (values for NavState), 5 m deep, inside the
/// vehicle envelope of config/firmware/npsauv_vehicle.toml (depth ≤ 10 m, |φ|, |θ| ≤ 0.35 rad, speed ≤ 3
/// m/s).
p::NavStateMsg navAt(std::uint32_t tick) {
  const double t = tick * 1e-3;
  p::NavStateMsg m;
  m.tick = tick;
  m.eta << 2.0 * std::sin(0.1 * t), 1.5 * std::sin(0.07 * t), 5.0 + 0.5 * std::sin(0.05 * t),
      0.05 * std::sin(0.2 * t), -0.03 * std::cos(0.2 * t), 3.1 * std::sin(0.01 * t);
  m.nu << 0.2 * std::cos(0.1 * t), 0.1 * std::cos(0.07 * t), 0.02, 0.01, -0.01, 0.03;
  return m;
}

// ---- fuzz_frames: action 0 = a raw frame with a known identifier and its DBC length ----------------------

/// Index of an identifier in FuzzFrames.cpp's kIds.
std::uint32_t idIndex(std::uint32_t id) {
  const std::uint32_t ids[] = {0x110U, 0x010U, 0x180U, 0x100U, 0x300U};
  for (std::uint32_t i = 0; i < 5; ++i) {
    if (ids[i] == id) {
      return i;
    }
  }
  return 0;
}

void frameAction(Bytes& b, const auv::hal::CanFrame& f) {
  b.push_back(0x00U);  // action 0: raw frame
  if (f.extended) {
    b.push_back(static_cast<std::uint8_t>(0x01U | (f.fd ? 0x02U : 0U)));
    put32(b, f.id);
  } else {
    b.push_back(static_cast<std::uint8_t>(0x04U | 0x08U | (f.fd ? 0x02U : 0U)));  // known id, DBC length
    put32(b, idIndex(f.id));
  }
  b.push_back(f.len);
  b.insert(b.end(), f.data.begin(), f.data.begin() + f.len);
}

void timeAction(Bytes& b, std::uint16_t us) {
  b.push_back(0x02U);
  b.push_back(static_cast<std::uint8_t>(us));
  b.push_back(static_cast<std::uint8_t>(us >> 8U));
}

void frames(const fs::path& dir) {
  p::AliveCounter nav_c, op_c, esc_c, cmd_c, st_c;
  auto op = [&](Bytes& b, p::OperatorCommand c) {
    p::EStopArmMsg m;
    m.command = c;
    auv::hal::CanFrame f;
    static_cast<void>(p::EStopArmCodec::encode(m, op_c.next(), f));
    frameAction(b, f);
  };
  {  // a navigation stream, with time passing
    Bytes b;
    for (std::uint32_t k = 0; k < 24; ++k) {
      auv::hal::CanFrame f;
      static_cast<void>(p::NavStateCodec::encode(navAt(1000U + k * 37U), nav_c.next(), f));
      frameAction(b, f);
      timeAction(b, 1000U);
    }
    timeAction(b, 30000U);  // stale
    write(dir, "nav_stream", b);
  }
  {  // the operator: Disarm, Arm, EStop, Disarm, Arm
    Bytes b;
    for (const p::OperatorCommand c :
         {p::OperatorCommand::kDisarm, p::OperatorCommand::kArm, p::OperatorCommand::kEStop,
          p::OperatorCommand::kDisarm, p::OperatorCommand::kArm}) {
      op(b, c);
      timeAction(b, 50000U);
    }
    write(dir, "operator", b);
  }
  {  // EscFeedback (no fault, T1 failed, full thrust), ThrusterCmd, ControllerStatus
    Bytes b;
    for (int k = 0; k < 3; ++k) {
      p::EscFeedbackMsg m;
      m.thrust_N << 10.0, -20.0, 30.5, -40.0, 0.0, 1.5, -2.5, 100.0;
      m.fault_mask = k == 1 ? 0x02U : 0x00U;
      if (k == 2) {
        m.thrust_N.setConstant(3276.7);
      }
      auv::hal::CanFrame f;
      static_cast<void>(p::EscFeedbackCodec::encode(m, esc_c.next(), f));
      frameAction(b, f);
    }
    for (int k = 0; k < 3; ++k) {
      p::ThrusterCmdMsg m;
      m.command << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6, 1.0, -1.0;
      m.nav_tick = 1000U + static_cast<std::uint32_t>(k);
      m.readiness = k == 0 ? p::ThrusterReadiness::kStandby : p::ThrusterReadiness::kEngaged;
      auv::hal::CanFrame f;
      static_cast<void>(p::ThrusterCmdCodec::encode(m, cmd_c.next(), f));
      frameAction(b, f);
    }
    p::ControllerStatusMsg s;
    s.state = p::ControllerState::kArmed;
    s.fault_flags = 0x100U;
    s.tick = 12345U;
    s.rx.bad_crc = 3U;
    auv::hal::CanFrame f;
    static_cast<void>(p::ControllerStatusCodec::encode(s, st_c.next(), f));
    frameAction(b, f);
    write(dir, "esc_cmd_status", b);
  }
  {  // DroneCAN esc.Status, classic (3 frames) and FD (1 frame), as raw extended frames
    Bytes b;
    for (const auto t : {p::dronecan::Transport::kClassic, p::dronecan::Transport::kFd}) {
      p::dronecan::EscStatusMsg m;
      m.error_count = 7U;
      m.voltage_V = 16.0F;
      m.current_A = 2.5F;
      m.temperature_K = 300.0F;
      m.rpm = 1200;
      m.power_rating_pct = 40U;
      m.esc_index = 3U;
      p::dronecan::TxFrames tx;
      static_cast<void>(p::dronecan::encodeEscStatus(m, 16U, 20U, 5U, t, tx));
      for (std::size_t i = 0; i < tx.count; ++i) {
        frameAction(b, tx.frame[i]);
      }
    }
    write(dir, "dronecan_esc_status", b);
  }
  {  // the encode actions (1) of every codec and a DroneCAN transfer action (3), small values
    Bytes b;
    for (std::uint8_t codec = 0; codec < 5; ++codec) {
      b.push_back(static_cast<std::uint8_t>(0x01U | (static_cast<unsigned>(codec) << 2U)));
      for (int i = 0; i < 40; ++i) {
        b.push_back(static_cast<std::uint8_t>(i * 7 + codec));
      }
    }
    for (const int sel : {0x03, 0x07}) {
      b.push_back(0x03U);
      b.push_back(static_cast<std::uint8_t>(sel));
      for (int i = 0; i < 30; ++i) {
        b.push_back(static_cast<std::uint8_t>(i * 13));
      }
    }
    write(dir, "encode_actions", b);
  }
}

// ---- fuzz_node: action sequences (FuzzNode.cpp's format) ------------------------------------------------

struct NodeSeq {
  Bytes b;
  std::uint32_t tick = 0U;
  explicit NodeSeq(std::uint8_t mode) { b.push_back(mode); }
  /// A valid NavState, the next tick, values near the paper's trajectory (raw LSBs).
  void nav() {
    const p::NavStateMsg m = navAt(tick);
    b.push_back(0x00U);  // action 0: valid NavState, full-range raw values
    b.push_back(0x02U);  // tick + 1
    ++tick;
    for (int i = 0; i < 12; ++i) {
      const double v = i < 6 ? m.eta(i) : m.nu(i - 6);
      put32(b, static_cast<std::uint32_t>(
                   static_cast<std::int32_t>(std::llround(v * p::NavStateCodec::format(i).scale))));
    }
  }
  void badNav() {
    b.push_back(0x02U);  // action 2: one value beyond its range
    b.push_back(0x02U);
    ++tick;
    for (int i = 0; i < 12; ++i) {
      put32(b, 1000U * static_cast<std::uint32_t>(i));
    }
    b.push_back(0x00U);  // x × 1e3
  }
  void op(p::OperatorCommand c) {
    b.push_back(static_cast<std::uint8_t>(0x03U | (static_cast<unsigned>(c) << 4U)));
    b.push_back(0x02U);  // no twist
  }
  void esc(std::uint8_t mask) {
    b.push_back(0x04U);
    b.push_back(mask);
    for (int i = 0; i < 8; ++i) {
      b.push_back(static_cast<std::uint8_t>(i * 3));
    }
  }
  void garbage() {
    b.push_back(0x15U);  // action 5, sealed
    b.push_back(0x05U);  // known id, DBC length
    b.push_back(0x02U);  // NavState
    for (int i = 0; i < 64; ++i) {
      b.push_back(static_cast<std::uint8_t>(i * 31));
    }
  }
  void iterate(std::uint8_t dt = 0x00U) {
    b.push_back(0x06U);
    b.push_back(dt);
  }
  void step(int n) {
    for (int i = 0; i < n; ++i) {
      nav();
      iterate();
    }
  }
  void bootAndArm() {
    op(p::OperatorCommand::kDisarm);
    step(12);
    op(p::OperatorCommand::kArm);
    step(20);
  }
};

void node(const fs::path& dir) {
  for (std::uint8_t mode = 0; mode < 4; ++mode) {
    const std::string suffix =
        std::string(mode & 1U ? "_lockstep" : "_free") + (mode & 2U ? "_vehicle" : "_paper");
    {
      NodeSeq s(mode);
      s.bootAndArm();
      s.step(30);
      write(dir, "arm_and_fly" + suffix, s.b);
    }
    {
      NodeSeq s(mode);
      s.bootAndArm();
      s.op(p::OperatorCommand::kEStop);
      s.step(5);
      s.op(p::OperatorCommand::kArm);  // no edge: refused
      s.step(3);
      s.op(p::OperatorCommand::kDisarm);
      s.step(3);
      s.op(p::OperatorCommand::kArm);
      s.step(10);
      write(dir, "estop_rearm" + suffix, s.b);
    }
    {
      NodeSeq s(mode);
      s.bootAndArm();
      for (int i = 0; i < 25; ++i) {
        s.iterate();  // no navigation: stale after nav_timeout
      }
      s.iterate(0xC5U);  // a long gap (stall)
      s.step(5);
      write(dir, "stale_and_stall" + suffix, s.b);
    }
    {
      NodeSeq s(mode);
      s.op(p::OperatorCommand::kArm);  // armed at power-up: never arms
      s.step(12);
      s.op(p::OperatorCommand::kArm);
      s.step(5);
      s.esc(0x01U);
      s.step(2);
      s.badNav();
      s.iterate();
      s.garbage();
      s.iterate();
      s.esc(0x00U);
      s.op(p::OperatorCommand::kDisarm);
      s.step(2);
      s.op(p::OperatorCommand::kArm);
      s.step(5);
      for (int i = 0; i < 25; ++i) {
        s.badNav();  // invalid navigation that persists: stale
        s.iterate();
      }
      write(dir, "arm_at_powerup_esc_fault_invalid_nav" + suffix, s.b);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_corpus <tests/fuzz/corpus>\n");
    return 2;
  }
  const fs::path root(argv[1]);
  frames(root / "fuzz_frames");
  node(root / "fuzz_node");
  return 0;
}
