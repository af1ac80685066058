// auv_ctl.cpp — the operator console (README.md, "Operator console"): arms, disarms and e-stops auv_fw and
// shows its ControllerStatus, over SocketCAN with the project's codecs. The command sequences, the alive
// counter handling and the texts are the OS-free library runtime/console (CommandSession.hpp says how a fresh
// process is acted on whatever counter the controller's receive channel last saw); this file is the command
// line, the CAN port, the clock and the exit statuses (runtime/console/ExitCode.hpp).
//   auv_ctl [-i IFACE | -c FIRMWARE.toml] [--timeout-s S] [--json|--kv] [-v] arm [--wait] [--arm-only]
//   auv_ctl ... disarm [--wait] | estop [--wait] | status | watch [--duration-s S]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <thread>

#include "config/FirmwareConfig.hpp"
#include "hal/linux/MonotonicClock.hpp"
#include "hal/linux/SocketCanPort.hpp"
#include "protocol/ControllerStatusCodec.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "runtime/console/BusWatch.hpp"
#include "runtime/console/CommandSession.hpp"
#include "runtime/console/ExitCode.hpp"
#include "runtime/console/StatusFormat.hpp"

namespace {

namespace lb = auv::hal::linux_backend;
namespace con = auv::console;
using con::ExitCode;

std::atomic<bool> g_stop{false};  // watch: set by SIGINT/SIGTERM
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onSignal(int /*sig*/) {
  g_stop.store(true, std::memory_order_relaxed);
}

constexpr double kNsPerS = 1e9;
constexpr std::uint64_t kWaitSliceNs = 50'000'000U;       //!< longest single wait on the socket [ns] (50 ms)
constexpr std::uint64_t kWatchWindowNs = 1'000'000'000U;  //!< one watch line per second [ns]
constexpr int kSendAttempts = 100;                        //!< a full TX queue is retried this often…
constexpr auto kSendRetryPause = std::chrono::milliseconds(1);  //!< …this far apart (100 ms in all)

struct Options {
  std::string interface;
  std::string config_path;
  double timeout_s = 2.0;
  bool json = false;
  bool kv = false;
  bool verbose = false;
  bool wait = false;
  bool arm_only = false;
  double duration_s = 0.0;
};

int exitWith(ExitCode c) {
  return con::toInt(c);
}

con::StatusFormat format(const Options& o) {
  if (o.json) {
    return con::StatusFormat::kJson;
  }
  return o.kv ? con::StatusFormat::kKeyValue : con::StatusFormat::kText;
}

std::string seconds(double s) {
  std::array<char, 32> buf{};
  static_cast<void>(std::snprintf(buf.data(), buf.size(), "%g", s));
  return buf.data();
}

/// -i wins, then -c's [can] interface, then vcan0. nullopt (message printed) when -c is rejected.
std::optional<std::string> resolveInterface(const Options& o) {
  if (!o.interface.empty()) {
    return o.interface;
  }
  if (o.config_path.empty()) {
    return std::string("vcan0");
  }
  auv::config::Loaded<auv::config::FirmwareConfig> loaded = auv::config::loadFirmware(o.config_path);
  if (!loaded.ok()) {
    for (const auv::config::ConfigError& e : loaded.errors) {
      std::cerr << "error: " << e.message() << "\n";
    }
    std::cerr << "auv_ctl: " << o.config_path
              << " rejected: no interface to use (or give -i); nothing sent\n";
    return std::nullopt;
  }
  return loaded.value->can_interface;
}

/// Why the port did not open, said so that the next step is obvious; the exit status for it.
ExitCode explainOpenError(const lb::SocketCanOpenResult& r, const std::string& ifname) {
  const std::string sys = r.sys_errno != 0 ? " (" + std::generic_category().message(r.sys_errno) + ")" : "";
  switch (r.error) {
    case lb::SocketCanOpenError::kNoSuchInterface:
      std::cerr << "auv_ctl: no CAN interface '" << ifname << "'" << sys
                << ". Name the vehicle's with -i or -c; a virtual one for tests: "
                   "ip link add dev vcan0 type vcan && ip link set up vcan0\n";
      return ExitCode::kInterface;
    case lb::SocketCanOpenError::kInterfaceDown:
      std::cerr << "auv_ctl: CAN interface '" << ifname << "' is down: ip link set up " << ifname << "\n";
      return ExitCode::kInterface;
    case lb::SocketCanOpenError::kNotCanInterface:
      std::cerr << "auv_ctl: '" << ifname
                << "' is not a CAN interface (its MTU is neither CAN's nor CAN FD's)\n";
      return ExitCode::kInterface;
    case lb::SocketCanOpenError::kNoCanSupport:
      std::cerr << "auv_ctl: this kernel has no SocketCAN" << sys
                << ": modprobe can-raw; for a virtual bus also modprobe vcan, then "
                   "ip link add dev vcan0 type vcan && ip link set up vcan0\n";
      return ExitCode::kInterface;
    case lb::SocketCanOpenError::kInvalidName:
      std::cerr << "auv_ctl: '" << ifname << "' is not an interface name (1 to 15 characters)\n";
      return ExitCode::kBadArguments;
    case lb::SocketCanOpenError::kNone:
    case lb::SocketCanOpenError::kTooManyFilters:
    case lb::SocketCanOpenError::kSocketOption:
    case lb::SocketCanOpenError::kBind:
      break;
  }
  std::cerr << "auv_ctl: cannot open CAN interface '" << ifname << "': " << lb::toString(r.error) << sys
            << "\n";
  return ExitCode::kInterface;
}

/// The port, filtered to ControllerStatus and EStopArm (commands, status) or unfiltered (watch).
std::unique_ptr<lb::SocketCanPort> openPort(const std::string& ifname, bool everything, ExitCode& why) {
  static constexpr std::array<auv::hal::CanIdFilter, 2> kFilters{{
      {auv::protocol::ControllerStatusCodec::kId, auv::hal::kStandardIdMask, false},
      {auv::protocol::EStopArmCodec::kId, auv::hal::kStandardIdMask, false},
  }};
  lb::SocketCanConfig cfg;
  cfg.interface_name = ifname;
  if (!everything) {
    cfg.filters = kFilters;
  }
  cfg.receive_error_frames = false;
  auto port = std::make_unique<lb::SocketCanPort>(cfg);
  const lb::SocketCanOpenResult r = port->open();
  if (!r.ok()) {
    why = explainOpenError(r, ifname);
    return nullptr;
  }
  return port;
}

const char* commandName(const auv::hal::CanFrame& f) {
  switch (f.data[auv::protocol::EStopArmCodec::kCommandByte]) {
    case 0U:
      return "Disarm";
    case 1U:
      return "Arm";
    case 2U:
      return "EStop";
    default:
      return "?";
  }
}

/// Send everything the session queued, then tell it when that was done (the receive timestamps' clock).
/// False (message printed) when the link refuses.
bool flush(lb::SocketCanPort& port, con::CommandSession& s, const Options& o, const std::string& ifname,
           const lb::MonotonicClock& clock) {
  auv::hal::CanFrame f{};
  bool sent = false;
  std::string said;  // -v lines, printed after the sends so that nothing slows them down
  while (s.takeFrame(f)) {
    sent = true;
    auv::hal::IoResult r = auv::hal::IoResult::kWouldBlock;
    for (int i = 0; i < kSendAttempts && r == auv::hal::IoResult::kWouldBlock; ++i) {
      r = port.send(f);
      if (r == auv::hal::IoResult::kWouldBlock) {
        std::this_thread::sleep_for(kSendRetryPause);
      }
    }
    if (r != auv::hal::IoResult::kOk) {
      std::cerr << "auv_ctl: cannot send EStopArm on " << ifname << ": "
                << (r == auv::hal::IoResult::kError ? "the link is down" : "the transmit queue stays full")
                << "\n";
      return false;
    }
    if (o.verbose) {
      said += std::string("auv_ctl: sent EStopArm ") + commandName(f) + " counter " +
              std::to_string(f.data[1] & 0x0FU) + "\n";
    }
  }
  if (sent) {
    s.markSent(clock.nowNs());
  }
  std::cerr << said;
  return true;
}

void printStatus(const auv::protocol::ControllerStatusMsg& m, const Options& o, bool full) {
  if (o.json || o.kv || full) {
    std::cout << con::formatStatus(m, format(o));
  } else {
    std::cout << con::statusLine(m) << "\n";
  }
  std::cout.flush();
}

/// Advice for a command the controller did not take, from what its status says.
std::string notTakenHint(con::Verb verb, const auv::protocol::ControllerStatusMsg& m) {
  const std::uint32_t f = m.fault_flags;
  const auto has = [f](const char* name) {
    for (const std::string& n : con::faultNames(f)) {
      if (n == name) {
        return true;
      }
    }
    return false;
  };
  if (has("Config")) {
    return "the controller has a permanent configuration fault: fix its configuration and restart it";
  }
  if (verb == con::Verb::kArm && m.state == auv::protocol::ControllerState::kFault) {
    return "an Arm alone does not leave fault: a Disarm -> Arm edge is needed (auv_ctl arm, without "
           "--arm-only)";
  }
  if (verb == con::Verb::kArm && has("NavStale")) {
    return "no fresh navigation: is the navigation source (auv_sim, the vehicle's NavState) running?";
  }
  if (verb == con::Verb::kArm && has("Envelope")) {
    return "the vehicle is outside the envelope of the firmware file's [envelope] table (roll, pitch, depth "
           "or speed): bring it back inside, then arm";
  }
  if (verb == con::Verb::kArm && (has("NavInvalid") || has("LoopStall") || has("CoreFault"))) {
    return "arming is refused while the controller reports these conditions";
  }
  return "another operator may be sending EStopArm at the same time (its alive counter and ours interleave)";
}

int report(const con::CommandSession& s, const Options& o, const std::string& ifname) {
  const std::string verb(con::verbName(s.verb()));
  const auto& last = s.lastStatus();
  switch (s.outcome()) {
    case con::SessionOutcome::kReached:
      if (s.verb() == con::Verb::kStatus) {
        printStatus(*last, o, true);
      } else {
        std::cerr << "auv_ctl: " << verb << ": done, the controller reports " << con::stateName(last->state)
                  << "\n";
        printStatus(*last, o, false);
      }
      return exitWith(ExitCode::kOk);
    case con::SessionOutcome::kSent:
      std::cerr << "auv_ctl: " << verb << ": sent " << s.framesQueued() << " EStopArm frames on " << ifname
                << " (not confirmed: --wait reads it back from ControllerStatus)\n";
      return exitWith(ExitCode::kOk);
    case con::SessionOutcome::kAlreadyArmed:
      std::cerr << "auv_ctl: arm: already armed, nothing sent\n";
      printStatus(*last, o, false);
      return exitWith(ExitCode::kOk);
    case con::SessionOutcome::kNotTaken:
      std::cerr << "auv_ctl: " << verb << ": not taken: the controller reports "
                << con::stateName(last->state) << " (faults " << con::faultList(last->fault_flags) << ") "
                << con::CommandSession::kEffectStatuses << " status frames after the command; "
                << notTakenHint(s.verb(), *last) << "\n";
      if (s.tx().othersSeen() > 0U) {
        std::cerr << "auv_ctl: note: " << s.tx().othersSeen() << " EStopArm frames of another sender were on "
                  << ifname << " meanwhile\n";
      }
      printStatus(*last, o, false);
      return exitWith(ExitCode::kNotReached);
    case con::SessionOutcome::kPending:
      break;
  }
  // Timed out.
  const std::string sent = s.framesQueued() > 0U ? " (the " + verb + " frames were sent)" : "";
  if (!last) {
    std::cerr << "auv_ctl: no ControllerStatus on " << ifname << " within " << seconds(o.timeout_s)
              << " s: is auv_fw running on " << ifname << "?" << sent << "\n";
    return exitWith(ExitCode::kControllerSilent);
  }
  if (s.phase() == con::SessionPhase::kWaitLeaveBoot) {
    std::cerr << "auv_ctl: arm: the controller is still in boot after " << seconds(o.timeout_s)
              << " s (it leaves boot on fresh navigation: is the navigation source running?); nothing sent\n";
  } else {
    std::cerr << "auv_ctl: " << verb << ": not confirmed within " << seconds(o.timeout_s)
              << " s (ControllerStatus frames stopped?); last: " << con::statusLine(*last) << sent << "\n";
  }
  printStatus(*last, o, false);
  return exitWith(ExitCode::kNotReached);
}

int runCommand(con::Verb verb, const Options& o, const std::string& ifname) {
  ExitCode why = ExitCode::kOk;
  const std::unique_ptr<lb::SocketCanPort> port = openPort(ifname, false, why);
  if (!port) {
    return exitWith(why);
  }
  lb::MonotonicClock clock;
  con::SessionOptions so;
  so.wait = o.wait;
  so.arm_only = o.arm_only;
  so.first_counter = 0U;  // any value works (CommandSession.hpp): the first frame of a command synchronises
  con::CommandSession s(verb, so);
  s.start();
  if (!flush(*port, s, o, ifname, clock)) {
    return exitWith(ExitCode::kInterface);
  }
  const auto timeout_ns = static_cast<std::uint64_t>(std::llround(o.timeout_s * kNsPerS));
  const std::uint64_t deadline = clock.nowNs() + timeout_ns;
  while (!s.done()) {
    const std::uint64_t now = clock.nowNs();
    if (now >= deadline) {
      break;
    }
    if (port->waitReadable(std::min(deadline - now, kWaitSliceNs)) == auv::hal::WaitResult::kCannotWait) {
      std::cerr << "auv_ctl: the CAN port on " << ifname << " closed\n";
      return exitWith(ExitCode::kInterface);
    }
    auv::hal::CanFrame f{};
    while (!s.done()) {
      const auv::hal::IoResult r = port->receive(f);
      if (r == auv::hal::IoResult::kWouldBlock) {
        break;
      }
      if (r == auv::hal::IoResult::kError) {
        std::cerr << "auv_ctl: CAN interface " << ifname << " went down\n";
        return exitWith(ExitCode::kInterface);
      }
      s.onFrame(f);
      // Sent before the next frame is looked at: the session counts status frames after its sends.
      if (!flush(*port, s, o, ifname, clock)) {
        return exitWith(ExitCode::kInterface);
      }
    }
  }
  return report(s, o, ifname);
}

int runWatch(const Options& o, const std::string& ifname) {
  ExitCode why = ExitCode::kOk;
  const std::unique_ptr<lb::SocketCanPort> port = openPort(ifname, true, why);
  if (!port) {
    return exitWith(why);
  }
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: the wait on the socket returns at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  lb::MonotonicClock clock;
  con::BusWatch watch;
  const std::uint64_t start = clock.nowNs();
  const std::uint64_t end = o.duration_s > 0.0
                                ? start + static_cast<std::uint64_t>(std::llround(o.duration_s * kNsPerS))
                                : std::numeric_limits<std::uint64_t>::max();
  std::uint64_t window_start = start;
  std::uint64_t next_line = start + kWatchWindowNs;
  while (true) {
    const std::uint64_t now = clock.nowNs();
    if (now >= next_line) {
      const double window_s = static_cast<double>(now - window_start) / kNsPerS;
      std::array<char, 24> stamp{};
      static_cast<void>(
          std::snprintf(stamp.data(), stamp.size(), "%7.1f s ", static_cast<double>(now - start) / kNsPerS));
      std::cout << stamp.data() << watch.line(window_s) << std::endl;
      window_start = now;
      next_line += kWatchWindowNs;
      if (next_line <= now) {
        next_line = now + kWatchWindowNs;
      }
    }
    if (now >= end || g_stop.load(std::memory_order_relaxed)) {
      break;
    }
    const std::uint64_t until = std::min(next_line, end);
    if (port->waitReadable(std::min(until - now, kWaitSliceNs)) == auv::hal::WaitResult::kCannotWait) {
      std::cerr << "auv_ctl: the CAN port on " << ifname << " closed\n";
      return exitWith(ExitCode::kInterface);
    }
    auv::hal::CanFrame f{};
    // Bounded per pass so the line still comes on time under a flood.
    for (int i = 0; i < 4096 && port->receive(f) == auv::hal::IoResult::kOk; ++i) {
      watch.onFrame(f);
    }
  }
  if (!watch.everSawStatus()) {
    std::cerr << "auv_ctl: no ControllerStatus on " << ifname << " while watching: is auv_fw running on "
              << ifname << "?\n";
    return exitWith(ExitCode::kControllerSilent);
  }
  return exitWith(ExitCode::kOk);
}

int run(int argc, char** argv) {
  CLI::App app{
      "auv_ctl: the operator console of auv_fw over SocketCAN (arm, disarm, e-stop, status, watch). "
      "Exit status: 0 ok, 1 internal, 2 bad arguments, 3 interface, 4 controller silent, "
      "5 not reached (README.md, Operator console)."};
  app.fallthrough();  // the global options may follow the command too
  Options o;
  app.add_option("-i,--interface", o.interface, "CAN interface (default: vcan0, or [can] interface of -c)");
  app.add_option("-c,--config", o.config_path,
                 "firmware TOML whose [can] interface to use (config/firmware/*.toml)");
  app.add_option("--timeout-s", o.timeout_s,
                 "longest wait for ControllerStatus / for the command's effect [s] (default 2)")
      ->check(CLI::PositiveNumber);
  auto* json = app.add_flag("--json", o.json, "print ControllerStatus as one JSON object");
  app.add_flag("--kv", o.kv, "print ControllerStatus as key=value lines")->excludes(json);
  app.add_flag("-v,--verbose", o.verbose, "say every EStopArm frame sent (command, alive counter)");

  CLI::App* arm = app.add_subcommand(
      "arm",
      "send the Disarm -> Arm edge (also re-arms after an e-stop or a fault); nothing if already armed");
  arm->add_flag("--wait", o.wait, "wait until ControllerStatus says armed");
  arm->add_flag("--arm-only", o.arm_only, "send the Arm alone, no Disarm first (refused after an e-stop)");
  CLI::App* disarm = app.add_subcommand("disarm", "send Disarm (zero thrust; also clears a fault)");
  disarm->add_flag("--wait", o.wait, "wait until ControllerStatus says disarmed");
  CLI::App* estop = app.add_subcommand("estop", "send EStop (zero thrust now, fault latched until re-armed)");
  estop->add_flag("--wait", o.wait, "wait until ControllerStatus says fault with EStop");
  CLI::App* status = app.add_subcommand("status", "wait for one ControllerStatus and print it decoded");
  CLI::App* watch = app.add_subcommand("watch", "one line per second: state, faults, timing, frame rates");
  watch->add_option("--duration-s", o.duration_s, "stop after this long [s] (default: until SIGINT)")
      ->check(CLI::PositiveNumber);
  app.require_subcommand(1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the usage error (or the help, rc 0)
    return rc == 0 ? exitWith(ExitCode::kOk) : exitWith(ExitCode::kBadArguments);
  }

  const std::optional<std::string> ifname = resolveInterface(o);
  if (!ifname) {
    return exitWith(ExitCode::kBadArguments);
  }
  if (watch->parsed()) {
    return runWatch(o, *ifname);
  }
  con::Verb verb = con::Verb::kStatus;
  if (arm->parsed()) {
    verb = con::Verb::kArm;
  } else if (disarm->parsed()) {
    verb = con::Verb::kDisarm;
  } else if (estop->parsed()) {
    verb = con::Verb::kEStop;
  } else if (!status->parsed()) {
    return exitWith(ExitCode::kBadArguments);
  }
  return runCommand(verb, o, *ifname);
}

}  // namespace

// The command line, TOML and iostreams may throw: reported, never escaped from main.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "auv_ctl: " << e.what() << "\n";
    return exitWith(ExitCode::kInternal);
  }
}
