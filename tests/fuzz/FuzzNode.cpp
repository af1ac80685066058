// FuzzNode.cpp — fuzz target fuzz_node (docs/fuzzing.md §2.3): the controller node as a state machine. One
// app::ControllerNode with the real control law (app::CoreControlLaw configured from the paper's NPS AUV
// II firmware file config/firmware/npsauv_paper.toml, or config/firmware/npsauv_vehicle.toml with its
// vehicle envelope; both loaded once) on the in-process bus (hal/inproc), driven by a sequence of actions
// the input chooses: valid NavState samples with arbitrary values, out-of-range and garbled frames,
// EStopArm with Disarm / Arm / EStop (or an invalid value) in any order, EscFeedback with fault masks, and
// time steps (each one loop iteration). After EVERY iteration the safety rules of firmware/app/Supervisor.hpp
// and docs/architecture.md §7 are checked against an independent model of what the node received
// (FuzzSupport.hpp ModelRx), aborting on a violation:
//   R1 every command the node produced is finite and in [−1, 1];
//   R2 not armed → the command is exactly zero and every ThrusterCmd sent this iteration is Standby zeros;
//      the law never steps unless armed;
//   R3 armed only from disarmed, on an iteration whose operator command is Arm with Disarm as the command
//      before it (an edge), navigation fresh (age ≤ nav_timeout), no invalid sample this iteration, inside
//      the vehicle envelope, the loop not stalled;
//   R4 an accepted EStop → fault with the e-stop reason and a zero command on that iteration;
//   R5 navigation older than nav_timeout (or none) → not armed (zero) on that iteration;
//   R6 a loop stalled longer than stall_timeout → not armed on that iteration;
//   R7 the law's input (the measurement it stepped on, and the node's measurement) is exactly the last
//      NavState the model accepted: a rejected frame never changes it;
//   R8 boot → disarmed only after boot_fresh_samples consecutive iterations with a new valid sample; fault is
//      left only to disarmed and only on a Disarm;
//   R9 the thrusters taken out of the allocation are the fault mask of the last accepted EscFeedback.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "FuzzSupport.hpp"
#include "app/ControllerNode.hpp"
#include "config/FirmwareConfig.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::fuzz {
namespace {

using protocol::OperatorCommand;

/// The real law, recording what it was stepped on (R7) and whether it stepped (R2).
class RecordingLaw final : public app::ControlLaw {
 public:
  bool init(const config::FirmwareConfig& fw) { return law_.init(fw.core, fw.initial_eta); }
  const core::CoreOutput& step(const core::Measurement& m, std::uint64_t tick) override {
    stepped = true;
    input = m;
    return law_.step(m, tick);
  }
  bool reset(const core::Vector6& eta) override { return law_.reset(eta); }
  void setFaultedThrusters(std::uint8_t mask) override {
    faulted = mask;
    law_.setFaultedThrusters(mask);
  }
  bool stepped = false;
  core::Measurement input{};
  std::uint8_t faulted = 0U;

 private:
  app::CoreControlLaw law_;
};

/// The two firmware files, loaded once.
struct Configs {
  std::optional<config::FirmwareConfig> paper;
  std::optional<config::FirmwareConfig> vehicle;
};

const Configs& configs() {
  static const Configs c = [] {
    Configs out;
    auto load = [](const char* name) {
      config::Loaded<config::FirmwareConfig> l =
          config::loadFirmware(std::string(AUV_CONFIG_DIR) + "/firmware/" + name);
      if (!l.ok()) {
        std::fprintf(stderr, "fuzz_node: cannot load %s:\n%s", name, config::formatErrors(l.errors).c_str());
        std::abort();
      }
      return std::move(*l.value);
    };
    out.paper = load("npsauv_paper.toml");
    out.vehicle = load("npsauv_vehicle.toml");
    return out;
  }();
  return c;
}

bool sameVector(const core::Vector6& a, const core::Vector6& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 6U) == 0;
}

/// Everything one input drives: bus, node, law and the model of what the node must have received.
struct Harness {
  hal::InProcessBus bus;
  hal::InProcessPort node_port;
  hal::InProcessPort peer;
  RecordingLaw law;
  std::optional<app::ControllerNode> node;
  app::ControllerNodeConfig cfg{};
  app::VehicleEnvelope envelope{};
  app::LoopTiming timing{};

  // What the peer sends.
  std::uint8_t nav_counter = 0U;
  std::uint8_t op_counter = 0U;
  std::uint8_t esc_counter = 0U;
  std::uint32_t nav_tick = 0U;
  std::vector<hal::CanFrame> in_flight;  //!< delivered to the node's queue, not yet drained

  // The model (docs/protocol.md §5 and Supervisor.hpp), fed every delivered frame in order.
  ModelRx nav_rx{protocol::NavStateCodec::kId, protocol::NavStateCodec::kLength};
  ModelRx op_rx{protocol::EStopArmCodec::kId, protocol::EStopArmCodec::kLength};
  ModelRx esc_rx{protocol::EscFeedbackCodec::kId, protocol::EscFeedbackCodec::kLength};
  bool have_nav = false;
  protocol::NavStateMsg nav{};                                 //!< the last NavState the model accepted
  std::uint64_t nav_ns = 0U;                                   //!< when
  std::uint8_t esc_mask = 0U;                                  //!< the last accepted EscFeedback's fault mask
  OperatorCommand previous_command = OperatorCommand::kEStop;  //!< the supervisor's start value
  std::uint32_t boot_count = 0U;
  app::SupervisorState state = app::SupervisorState::kBoot;
  std::uint64_t now_ns = 1'000'000'000U;
  std::uint64_t last_done_ns = app::SupervisorInput::kNoStepYet;

  explicit Harness(std::uint8_t mode) {
    const bool vehicle = (mode & 2U) != 0U;
    const config::FirmwareConfig& fw = vehicle ? *configs().vehicle : *configs().paper;
    const bool lock_step = (mode & 1U) != 0U;
    // The node's configuration is the paper file's (timeouts, boot count), with the vehicle file's envelope
    // for the vehicle: only the rules of Supervisor.hpp are modelled here, so nothing else of the vehicle
    // file's node configuration is taken (docs/fuzzing.md §2.3).
    cfg = configs().paper->nodeConfig(lock_step ? config::LoopTiming::kLockStep
                                                : config::LoopTiming::kFreeRunning);
    if (vehicle) {
      cfg.supervisor.envelope = fw.envelope;
    }
    envelope = cfg.supervisor.envelope;
    AUV_FUZZ_CHECK(bus.attach(node_port) && bus.attach(peer), "bus takes both ports");
    AUV_FUZZ_CHECK(law.init(fw), "the shipped firmware's law initialises");
    node.emplace(node_port, law, cfg);
  }

  void send(const hal::CanFrame& f) {
    if (peer.send(f) == hal::IoResult::kOk) {
      in_flight.push_back(f);  // delivered (a full queue or a malformed frame delivers nothing)
    }
  }

  // ---- actions ----

  /// A NavState with values from the input: in range (`valid`) or with one value beyond its range.
  void navState(ByteReader& in, std::uint8_t sel, bool valid) {
    protocol::NavStateMsg m{};
    const std::uint8_t tick_mode = in.u8();
    nav_tick = (tick_mode & 3U) == 0U ? in.u32() : ((tick_mode & 3U) == 1U ? nav_tick : nav_tick + 1U);
    m.tick = nav_tick;
    hal::CanFrame f{};
    // Small values (±3 LSB·32767: near the origin, where the vehicle flies) or anywhere in the range.
    const bool small = (sel & 0x10U) != 0U;
    for (int i = 0; i < 12; ++i) {
      const protocol::FixedPoint& fp = protocol::NavStateCodec::format(i);
      const std::int32_t raw_in = in.i32();
      std::int64_t raw = small ? raw_in % 32768 * 100 : raw_in % (fp.raw_max + 1);
      raw = raw > fp.raw_max ? fp.raw_max : (raw < fp.raw_min ? fp.raw_min : raw);
      const double v = static_cast<double>(raw) * fp.factor;
      (i < 6 ? m.eta(i) : m.nu(i - 6)) = v;
    }
    const protocol::NavStateCodec::Overflow ov =
        valid ? protocol::NavStateCodec::Overflow::kClamp : protocol::NavStateCodec::Overflow::kMark;
    if (!valid) {
      const int i = in.u8() % 12;
      (i < 6 ? m.eta(i) : m.nu(i - 6)) *= 1e3;  // beyond the range (or 0: then the sample stays valid)
      if (i == protocol::kWireRoll || i == protocol::kWireYaw) {
        (i < 6 ? m.eta(i) : m.nu(i - 6)) = 1e9;  // wrapped angles never overflow: use a non-angle bound
        m.eta(protocol::kWireX) = 2e5;
      }
    }
    static_cast<void>(protocol::NavStateCodec::encode(m, nav_counter++, f, ov));
    if ((sel & 0x20U) != 0U) {
      nav_counter = static_cast<std::uint8_t>(nav_counter + in.u8());  // a counter jump (or none)
    }
    send(f);
  }

  void operatorCommand(ByteReader& in, std::uint8_t sel) {
    hal::CanFrame f{};
    protocol::EStopArmMsg m{};
    m.command = static_cast<OperatorCommand>((sel >> 4U) % 3U);
    static_cast<void>(protocol::EStopArmCodec::encode(m, op_counter++, f));
    const std::uint8_t twist = in.u8();
    if ((twist & 0x07U) == 0U) {
      f.data[2] = static_cast<std::uint8_t>(3U + (twist >> 3U));  // a command outside the enum, sealed
      seal(f);
    } else if ((twist & 0x07U) == 1U) {
      op_counter = static_cast<std::uint8_t>(op_counter + (twist >> 3U));  // a counter jump
    }
    send(f);
  }

  void escFeedback(ByteReader& in, std::uint8_t sel) {
    protocol::EscFeedbackMsg m{};
    m.fault_mask = in.u8();
    for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
      m.thrust_N(i) = static_cast<double>(static_cast<std::int8_t>(in.u8())) * 10.0;
    }
    hal::CanFrame f{};
    static_cast<void>(protocol::EscFeedbackCodec::encode(m, esc_counter++, f));
    if ((sel & 0x10U) != 0U) {
      f.data[4] = 0x00U;
      f.data[5] = 0x80U;  // thrust 0 = raw −32768: out of range, sealed
      seal(f);
    }
    send(f);
  }

  /// Any frame: identifier (ours or not), flags, length and bytes from the input; sometimes sealed.
  void garbled(ByteReader& in, std::uint8_t sel) {
    constexpr std::array<std::uint32_t, 5> kIds{0x010U, 0x100U, 0x110U, 0x180U, 0x300U};
    constexpr std::array<std::uint8_t, 5> kLengths{3U, 24U, 64U, 20U, 32U};
    hal::CanFrame f{};
    const std::uint8_t flags = in.u8();
    const std::size_t which = in.u8() % kIds.size();
    f.id = (flags & 1U) != 0U ? kIds[which] : static_cast<std::uint32_t>(in.u16() & hal::kStandardIdMask);
    f.extended = (flags & 2U) != 0U;
    f.len = (flags & 4U) != 0U ? kLengths[which] : static_cast<std::uint8_t>(in.u8() % 65U);
    f.fd = f.len > 8U || (flags & 8U) != 0U;
    in.bytes(f.data.data(), f.len);
    if ((sel & 0x10U) != 0U && f.len >= 1U) {
      seal(f);
    }
    send(f);
  }

  // ---- one iteration and the rules ----

  void iterate(std::uint64_t dt_ns) {
    now_ns += dt_ns;
    bus.setTimeNs(now_ns);
    // The model takes the delivered frames in order, as the node's drain will.
    bool nav_new = false;
    bool nav_invalid = false;
    bool estop = false;
    std::optional<OperatorCommand> command;
    for (const hal::CanFrame& f : in_flight) {
      if (f.extended) {
        continue;
      }
      if (f.id == protocol::NavStateCodec::kId) {
        protocol::NavStateMsg m{};
        const protocol::DecodeStatus ds = protocol::NavStateCodec::decode(f, m);
        const ModelRx::Verdict v = nav_rx.offer(f, ds);
        if (v == ModelRx::Verdict::kAccepted) {
          nav = m;
          nav_ns = now_ns;
          have_nav = true;
          nav_new = true;
        }
        nav_invalid = nav_invalid || v == ModelRx::Verdict::kOutOfRange;
      } else if (f.id == protocol::EStopArmCodec::kId) {
        protocol::EStopArmMsg m{};
        const protocol::DecodeStatus ds = protocol::EStopArmCodec::decode(f, m);
        if (op_rx.offer(f, ds) == ModelRx::Verdict::kAccepted) {
          estop = estop || m.command == OperatorCommand::kEStop;
          command = m.command;
        }
      } else if (f.id == protocol::EscFeedbackCodec::kId) {
        protocol::EscFeedbackMsg m{};
        const protocol::DecodeStatus ds = protocol::EscFeedbackCodec::decode(f, m);
        if (esc_rx.offer(f, ds) == ModelRx::Verdict::kAccepted) {
          esc_mask = m.fault_mask;
        }
      }
    }
    in_flight.clear();
    if (estop) {
      command = OperatorCommand::kEStop;  // two commands in one iteration: an EStop is never overwritten
    }

    law.stepped = false;
    timing.last_iteration_done_ns = last_done_ns;
    const app::NodeTelemetry& t = node->tick(now_ns, timing);
    const app::SupervisorDecision& d = node->supervisor().decision();
    const app::SupervisorState s = d.state;
    const bool armed = s == app::SupervisorState::kArmed;

    // What went out on the bus this iteration.
    hal::CanFrame out{};
    while (peer.receive(out) == hal::IoResult::kOk) {
      if (out.id != protocol::ThrusterCmdCodec::kId) {
        continue;
      }
      protocol::ThrusterCmdMsg cmd{};
      AUV_FUZZ_CHECK(protocol::ThrusterCmdCodec::decode(out, cmd) == protocol::DecodeStatus::kOk,
                     "the node's ThrusterCmd decodes");
      if (!armed) {
        AUV_FUZZ_CHECK(cmd.readiness == protocol::ThrusterReadiness::kStandby && cmd.command.isZero(0.0),
                       "R2: not armed -> every ThrusterCmd sent is Standby zeros");
      }
    }

    const std::uint64_t nav_age = have_nav ? (now_ns > nav_ns ? now_ns - nav_ns : 0U) : ~std::uint64_t{0};
    const bool stale = nav_age > cfg.supervisor.nav_timeout_ns;
    const bool stalled = last_done_ns != app::SupervisorInput::kNoStepYet && now_ns > last_done_ns &&
                         now_ns - last_done_ns > cfg.supervisor.stall_timeout_ns;

    // R1
    AUV_FUZZ_CHECK(t.command.allFinite() && t.command.cwiseAbs().maxCoeff() <= 1.0,
                   "R1: every command finite and in [-1, 1]");
    // R2
    if (!armed) {
      AUV_FUZZ_CHECK(t.command.isZero(0.0) && t.readiness == protocol::ThrusterReadiness::kStandby,
                     "R2: no non-zero or Engaged command unless armed");
      AUV_FUZZ_CHECK(!law.stepped, "R2: the law steps only when armed");
    }
    // R3
    if (armed && state != app::SupervisorState::kArmed) {
      AUV_FUZZ_CHECK(state == app::SupervisorState::kDisarmed, "R3: armed only from disarmed");
      AUV_FUZZ_CHECK(command == OperatorCommand::kArm && previous_command == OperatorCommand::kDisarm,
                     "R3: armed only on a Disarm -> Arm edge");
      AUV_FUZZ_CHECK(!stale && !nav_invalid, "R3: armed only with fresh, valid navigation");
      AUV_FUZZ_CHECK(envelope.contains(nav.eta, nav.nu), "R3: armed only inside the vehicle envelope");
      AUV_FUZZ_CHECK(!stalled, "R3: armed only when the loop is not stalled");
    }
    // R4
    if (estop) {
      AUV_FUZZ_CHECK(s == app::SupervisorState::kFault && (d.fault_reasons & app::kReasonEStop) != 0U,
                     "R4: an EStop faults with the e-stop reason on the same iteration");
      AUV_FUZZ_CHECK(t.command.isZero(0.0), "R4: an EStop zeroes the command on the same iteration");
    }
    // R5, R6
    if (stale) {
      AUV_FUZZ_CHECK(!armed && t.command.isZero(0.0),
                     "R5: stale navigation -> zero command on that iteration");
    }
    if (stalled) {
      AUV_FUZZ_CHECK(!armed, "R6: a stalled loop is not armed");
    }
    // R7
    if (law.stepped) {
      AUV_FUZZ_CHECK(have_nav && !stale, "R7: the law steps only on fresh navigation");
      AUV_FUZZ_CHECK(sameVector(law.input.eta, nav.eta) && sameVector(law.input.nu, nav.nu),
                     "R7: the law's input is the last accepted NavState");
    }
    if (have_nav && !stale) {
      AUV_FUZZ_CHECK(sameVector(t.measurement.eta, nav.eta) && sameVector(t.measurement.nu, nav.nu),
                     "R7: the node's measurement is the last accepted NavState");
    }
    // R8
    if (state == app::SupervisorState::kBoot) {
      if (stale || nav_invalid) {
        boot_count = 0U;
      } else if (nav_new) {
        ++boot_count;
      }
      if (s != app::SupervisorState::kBoot) {
        AUV_FUZZ_CHECK(s == app::SupervisorState::kDisarmed || s == app::SupervisorState::kFault,
                       "R8: boot leaves to disarmed (or fault on an EStop)");
        AUV_FUZZ_CHECK(s == app::SupervisorState::kFault || boot_count >= cfg.supervisor.boot_fresh_samples,
                       "R8: boot -> disarmed after boot_fresh_samples consecutive fresh samples");
      }
    }
    if (state == app::SupervisorState::kFault && s != app::SupervisorState::kFault) {
      AUV_FUZZ_CHECK(s == app::SupervisorState::kDisarmed && command == OperatorCommand::kDisarm,
                     "R8: fault is left only to disarmed, on a Disarm");
    }
    // R9
    AUV_FUZZ_CHECK(node->faultedThrusters() == esc_mask && law.faulted == esc_mask,
                   "R9: the allocation's faulted thrusters are the last accepted EscFeedback mask");

    if (command.has_value()) {
      previous_command = *command;
    }
    state = s;
    last_done_ns = now_ns;
  }
};

/// Time step of one iteration from one byte: mostly about one period, sometimes long gaps.
std::uint64_t stepNs(std::uint8_t b, const app::ControllerNodeConfig& cfg) {
  switch (b >> 6U) {
    case 0U:
      return cfg.period_ns;  // the nominal period
    case 1U:
      return std::uint64_t{b & 0x3FU} * cfg.period_ns / 16U;  // 0 … 4 periods
    case 2U:
      return cfg.supervisor.nav_timeout_ns + std::uint64_t{b & 0x3FU} * cfg.period_ns / 8U -
             4U * cfg.period_ns;
    default:
      return std::uint64_t{b & 0x3FU} * 50'000'000U;  // up to 3 s: stale and stalled
  }
}

}  // namespace
}  // namespace auv::fuzz

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  static_cast<void>(auv::fuzz::configs());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auv::fuzz;
  ByteReader in(data, size);
  static std::optional<Harness> h;  // static storage: the node and the law are large for a stack
  h.emplace(in.u8());
  // Bounded work per input: at most 512 iterations and 1024 actions.
  int iterations = 0;
  for (int action = 0; action < 1024 && iterations < 512 && !in.empty(); ++action) {
    const std::uint8_t sel = in.u8();
    switch (sel & 7U) {
      case 0U:
      case 1U:
        h->navState(in, sel, true);
        break;
      case 2U:
        h->navState(in, sel, false);
        break;
      case 3U:
        h->operatorCommand(in, sel);
        break;
      case 4U:
        h->escFeedback(in, sel);
        break;
      case 5U:
        h->garbled(in, sel);
        break;
      default:
        h->iterate(stepNs(in.u8(), h->cfg));
        ++iterations;
        break;
    }
  }
  h->iterate(h->cfg.period_ns);
  // AUV_FUZZ_NODE_STATS=1: one line per input with what it reached (how deep a corpus goes; docs/fuzzing.md).
  static const bool stats = std::getenv("AUV_FUZZ_NODE_STATS") != nullptr;
  if (stats) {
    const auto& c = h->node->supervisor().counters();
    std::fprintf(stderr,
                 "fuzz_node: %d iterations, %u arms, %u refusals, %u faults, %u estops, %llu law steps\n",
                 iterations + 1, c.arms, c.arm_refusals, c.faults, c.estops,
                 static_cast<unsigned long long>(h->node->stats().steps));
  }
  h.reset();
  return 0;
}
