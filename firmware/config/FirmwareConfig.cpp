// FirmwareConfig.cpp — see FirmwareConfig.hpp. One parameter table per section (ParamTable.hpp); the
// loop period and the named files are handled after the tables are read, and so is the [dronecan] table's
// per-thruster arrays and its checks between keys (they need the thruster count and the loop rate).
#include "config/FirmwareConfig.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <vector>

#include "config/ConfigPath.hpp"
#include "config/ControllerConfig.hpp"
#include "config/ParamTable.hpp"
#include "config/ThrusterConfig.hpp"
#include "config/TomlFile.hpp"
#include "config/TomlReader.hpp"
#include "config/TrajectoryConfig.hpp"
#include "protocol/DroneCanBusLoad.hpp"

namespace auv::config {

namespace {

using F = FirmwareConfig;

constexpr std::array<EnumName<LoopTiming>, 2> kTimings{
    {{"free_running", LoopTiming::kFreeRunning}, {"lock_step", LoopTiming::kLockStep}}};

constexpr std::array<EnumName<app::EscProtocol>, 2> kEscProtocols{
    {{"auv", app::EscProtocol::kAuv}, {"dronecan", app::EscProtocol::kDroneCan}}};
constexpr std::array<EnumName<app::EscTransport>, 2> kEscTransports{
    {{"classic", app::EscTransport::kClassic}, {"fd", app::EscTransport::kFd}}};

constexpr std::size_t kMaxInterfaceName = 15U;  // IFNAMSIZ − 1 (Linux <net/if.h>)

// DroneCAN (docs/dronecan.md): node IDs 1 … 127 (0 = anonymous), 5-bit transfer priority, RawCommand
// `saturated int14[<=20] cmd` (element indices 0 … 19).
constexpr int kMaxNodeId = 127;
constexpr int kMaxPriority = 31;
constexpr int kMaxEscIndex = static_cast<int>(protocol::kRawCommandMaxCommands) - 1;
constexpr int kMaxRateDivisor = 100;
constexpr double kMaxStatusRate_hz = 1000.0;
constexpr double kMaxStatusTimeout_s = 10.0;
constexpr double kMinMissedStatus = 2.0;  // status_timeout_s ≥ this many esc.Status periods

/// A [can] esc_protocol row: a choice stored in FirmwareConfig::esc (a member of a member, which the
/// choice<> factory cannot bind).
constexpr Param<F> escProtocolRow() {
  Param<F> p{"esc_protocol", ParamKind::kEnum, Presence::kOptional, "",
             "protocol of the thruster commands: this project's ThrusterCmd (docs/protocol.md) or DroneCAN "
             "esc.RawCommand ([dronecan], docs/dronecan.md)"};
  p.read = [](TomlReader& r, const Param<F>& row, F& s) {
    return r.readEnum(row.key, s.esc.protocol, row.presence, kEscProtocols);
  };
  p.show = [](const F& s) {
    return tomlString(s.esc.protocol == app::EscProtocol::kDroneCan ? "dronecan" : "auv");
  };
  p.choices = [] { return tomlString(kEscProtocols[0].name) + ", " + tomlString(kEscProtocols[1].name); };
  return p;
}

/// A per-thruster integer array of [dronecan], read by the section's code.
constexpr Param<app::DroneCanConfig> perThruster(std::string_view key, std::int64_t min, std::int64_t max,
                                                 std::string_view doc, std::string_view range_note) {
  Param<app::DroneCanConfig> p =
      documented<app::DroneCanConfig>(key, ParamKind::kIntegers, Presence::kOptional, "-", doc, range_note);
  p.min = min;
  p.max = max;
  return p;
}

constexpr std::array<Param<F>, 1> kRoot{{
    documented<F>("include", ParamKind::kString, Presence::kOptional, "",
                  "a file this one is laid over (keys here win); relative to this file; see "
                  "docs/configuration.md",
                  "a file, up to 4 nested, no cycles"),
}};

constexpr std::array<Param<F>, 5> kFirmware{{
    text<&F::name>("name", Presence::kRequired, "name of the configuration (logs, telemetry)"),
    text<&F::controller_file>("controller", Presence::kRequired,
                              "controller file (config/controller/), relative to the file that states it"),
    text<&F::thrusters_file>("thrusters", Presence::kRequired,
                             "the controller's thruster file (config/vehicles/), relative to the file that "
                             "states it"),
    text<&F::trajectory_file>("trajectory", Presence::kRequired,
                              "trajectory file (config/trajectories/), relative to the file that states it"),
    numbers<&F::initial_eta>("initial_eta", Presence::kOptional, NumberCheck::anyFinite(),
                             "m (x, y, z), rad (φ, θ, ψ)", "reference rest pose until the first arming"),
}};

constexpr std::array<Param<F>, 2> kCan{{
    withRangeNote(text<&F::can_interface>("interface", Presence::kOptional, "SocketCAN interface of the bus"),
                  "1 to 15 characters (Linux IFNAMSIZ)"),
    escProtocolRow(),
}};

using D = app::DroneCanConfig;

constexpr std::array<Param<D>, 9> kDroneCan{{
    integer<&D::node_id>("node_id", Presence::kOptional, 1, kMaxNodeId, "-",
                         "this controller's DroneCAN node ID (source of RawCommand)"),
    integer<&D::priority>("priority", Presence::kOptional, 0, kMaxPriority, "-",
                          "transfer priority of RawCommand; 0 is the highest"),
    integer<&D::rate_divisor>("rate_divisor", Presence::kOptional, 1, kMaxRateDivisor, "-",
                              "RawCommand every N loop periods (rate_hz / N); the bus budget sets the "
                              "smallest N"),
    choice<&D::transport, kEscTransports>("transport", Presence::kOptional,
                                          "frame format of the ESC traffic: classic CAN (8-byte frames) or "
                                          "CAN FD (64-byte frames, bit-rate switch)"),
    perThruster("esc_index", 0, kMaxEscIndex,
                "per thruster: the RawCommand element (the ESC's esc_index) that drives it; default 0, 1, "
                "2, … (thruster i → element i)",
                "one per thruster, each in [0, 19], distinct"),
    perThruster("direction", -1, 1,
                "per thruster: +1, or -1 when the ESC/propeller turns the other way (RawCommand = "
                "direction · command); default all +1",
                "one per thruster, each +1 or -1"),
    withRangeNote(number<&D::status_rate_hz>("status_rate_hz", Presence::kOptional,
                                             NumberCheck::leftOpen(0.0, kMaxStatusRate_hz), "Hz",
                                             "each ESC's esc.Status rate (the bus budget; the simulator's "
                                             "ESCs send at this rate)"),
                  "in (0, 1000], <= rate_hz"),
    withRangeNote(
        number<&D::status_timeout_s>("status_timeout_s", Presence::kOptional,
                                     NumberCheck::closed(0.0, kMaxStatusTimeout_s), "s",
                                     "an ESC without esc.Status for this long counts as failed; 0 = "
                                     "not supervised"),
        "0, or in [2/status_rate_hz, 10]"),
    withRangeNote(integer<&D::esc_node_id_base>("esc_node_id_base", Presence::kOptional, 1, kMaxNodeId, "-",
                                                "ESC node IDs are esc_node_id_base + esc_index"),
                  "[1, 127], base + max(esc_index) <= 127, node_id not among them"),
}};

constexpr std::array<Param<F>, 5> kLoop{{
    integer<&F::rate_hz>("rate_hz", Presence::kRequired, kMinLoopRate_hz, kMaxLoopRate_hz, "Hz",
                         "control loop rate, stated only here: the controller's, trajectory's and "
                         "allocation's dt_s are 1/rate_hz"),
    choice<&F::timing, kTimings>("timing", Presence::kOptional,
                                 "free-running on the vehicle's clock, or lock-step with a simulator "
                                 "(auv_fw --timing overrides)"),
    integer<&F::fifo_priority>("fifo_priority", Presence::kOptional, 0, 99, "-",
                               "SCHED_FIFO priority of the loop thread; 0 = no SCHED_FIFO"),
    integer<&F::cpu>("cpu", Presence::kOptional, -1, 1023, "-",
                     "CPU the loop thread is pinned to; -1 = none"),
    number<&F::lock_step_poll_s>("lock_step_poll_s", Presence::kOptional, NumberCheck::leftOpen(0.0, 0.1),
                                 "s",
                                 "longest wait for a frame in lock-step before the supervisor looks again"),
}};

constexpr std::array<Param<F>, 5> kSafety{{
    withRangeNote(
        number<&F::nav_timeout_s>("nav_timeout_s", Presence::kOptional, NumberCheck::leftOpen(0.0, 10.0), "s",
                                  "NavState older than this is stale: fault when armed"),
        "in (0, 10], > 1/rate_hz"),
    withRangeNote(
        number<&F::stall_timeout_s>("stall_timeout_s", Presence::kOptional, NumberCheck::leftOpen(0.0, 10.0),
                                    "s", "no completed iteration for this long: fault"),
        "in (0, 10], > 1/rate_hz"),
    integer<&F::boot_fresh_samples>("boot_fresh_samples", Presence::kOptional, 0,
                                    app::SupervisorConfig::kMaxBootFreshSamples, "-",
                                    "consecutive fresh NavState samples before boot → disarmed"),
    number<&F::lock_step_nav_timeout_s>("lock_step_nav_timeout_s", Presence::kOptional,
                                        NumberCheck::leftOpen(0.0, 60.0), "s",
                                        "nav_timeout_s in lock-step (the simulator sets the pace)"),
    number<&F::lock_step_stall_timeout_s>("lock_step_stall_timeout_s", Presence::kOptional,
                                          NumberCheck::leftOpen(0.0, 60.0), "s",
                                          "stall_timeout_s in lock-step"),
}};

using E = app::VehicleEnvelope;

/// The schema's default column of an optional safety key whose absence switches its rule off.
template <typename S>
std::string absentNotChecked(const S& /*defaults*/) {
  return "absent: not checked";
}

/// One optional bound of [envelope] or [navigation]: absent means not checked (the member's default is ±∞,
/// which no file can write: every number read must be finite).
template <auto M>
constexpr auto bound(std::string_view key, NumberCheck check, std::string_view unit, std::string_view doc) {
  auto p = number<M>(key, Presence::kOptional, check, unit, doc);
  p.show = [](const auto& defaults) { return absentNotChecked(defaults); };
  return p;
}

// Ranges: what NavState can carry (config/can/auv.dbc: roll ±π, pitch ±π/2, z ±100 km, u, v, w ±50 m/s).
constexpr double kMaxEnvelopeDepth_m = 1.0e5;
constexpr double kMaxEnvelopeSpeed_m_s = 50.0;

constexpr std::array<Param<E>, 5> kEnvelope{{
    bound<&E::max_roll_rad>("max_roll_rad", NumberCheck::leftOpen(0.0, std::numbers::pi), "rad",
                            "largest accepted |roll| of the navigation sample"),
    bound<&E::max_pitch_rad>("max_pitch_rad", NumberCheck::leftOpen(0.0, std::numbers::pi / 2.0), "rad",
                             "largest accepted |pitch| of the navigation sample"),
    bound<&E::max_depth_m>("max_depth_m", NumberCheck::closed(-kMaxEnvelopeDepth_m, kMaxEnvelopeDepth_m), "m",
                           "largest accepted depth z (NED, positive down)"),
    withRangeNote(bound<&E::min_depth_m>("min_depth_m",
                                         NumberCheck::closed(-kMaxEnvelopeDepth_m, kMaxEnvelopeDepth_m), "m",
                                         "smallest accepted depth z (e.g. -1: not more than 1 m above the "
                                         "surface)"),
                  "in [-100000, 100000], < max_depth_m"),
    bound<&E::max_speed_m_s>("max_speed_m_s", NumberCheck::leftOpen(0.0, kMaxEnvelopeSpeed_m_s), "m/s",
                             "largest accepted linear speed |(u, v, w)|"),
}};

using G = app::NavGateConfig;

/// [navigation] frozen_samples: absent (0) means not checked; 1 would reject every sample after the first.
constexpr Param<G> frozenRule() {
  Param<G> p = integer<&G::frozen_samples>("frozen_samples", Presence::kOptional, 2, 1'000'000, "-",
                                           "reject the N-th consecutive bit-identical sample (eta and nu) "
                                           "and every one after it");
  p.show = &absentNotChecked<G>;
  return p;
}

// Ranges: per sample, what NavState can carry at all (config/can/auv.dbc: positions ±100 km, angles ±π,
// u, v, w ±50 m/s) — beyond them a bound checks nothing and is a typo.
constexpr double kMaxGatePosition_m = 1.0e5;
constexpr double kMaxGateVelocity_m_s = 50.0;

constexpr std::array<Param<G>, 5> kNavigation{{
    bound<&G::max_position_step_m>("max_position_step_m", NumberCheck::leftOpen(0.0, kMaxGatePosition_m), "m",
                                   "largest accepted |(x, y, z) - previous accepted| per sample"),
    bound<&G::max_attitude_step_rad>("max_attitude_step_rad", NumberCheck::leftOpen(0.0, std::numbers::pi),
                                     "rad",
                                     "largest accepted |roll, pitch or yaw step| per sample, each "
                                     "wrapped to (-pi, pi]"),
    bound<&G::max_velocity_step_m_s>("max_velocity_step_m_s",
                                     NumberCheck::leftOpen(0.0, kMaxGateVelocity_m_s), "m/s",
                                     "largest accepted |(u, v, w) - previous accepted| per sample"),
    bound<&G::max_position_residual_m>("max_position_residual_m",
                                       NumberCheck::leftOpen(0.0, kMaxGatePosition_m), "m",
                                       "largest accepted |position change - R(eta) (u, v, w) dt| per sample"),
    frozenRule(),
}};

constexpr std::array<Param<F>, 2> kTelemetry{{
    integer<&F::telemetry_every>("every", Presence::kOptional, 1, 1'000'000, "-",
                                 "one CSV row per N answered samples (lock-step) or iterations"),
    integer<&F::status_every>("status_every", Presence::kOptional, 1, 1000, "-",
                              "ControllerStatus frame every N iterations"),
}};

struct SectionOf {
  std::string_view name;
  Presence presence;
  std::span<const Param<F>> rows;
  std::string_view doc;
};

constexpr std::array<SectionOf, 5> kSections{{
    {"firmware", Presence::kRequired, kFirmware, ""},
    {"can", Presence::kOptional, kCan, ""},
    {"loop", Presence::kRequired, kLoop, ""},
    {"safety", Presence::kOptional, kSafety,
     "Free-running bounds; the supervisor faults on stale navigation or a stalled loop."},
    {"telemetry", Presence::kOptional, kTelemetry, ""},
}};

std::uint64_t toNs(double s) {
  return static_cast<std::uint64_t>(std::llround(s * 1e9));
}

std::string percent(double fraction) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * fraction);
  return n > 0 ? std::string(buf) : std::string("?");
}

/// What a node is, for "expected …, got <kind>".
std::string kindOf(const toml::node& node) {
  if (node.is_integer()) {
    return "an integer";
  }
  if (node.is_floating_point()) {
    return "a floating-point number";
  }
  if (node.is_string()) {
    return "a string";
  }
  if (node.is_boolean()) {
    return "a boolean";
  }
  if (node.is_array()) {
    return "an array";
  }
  return node.is_table() ? "a table" : "a value of another type";
}

/// A rate for messages: 4 significant digits, "250 Hz", "333.3 Hz".
std::string hz(double rate_hz) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.4g Hz", rate_hz);
  return n > 0 ? std::string(buf) : std::string("?");
}

std::string lineText(const toml::node& node) {
  const std::size_t line = node.source().begin.line;
  return line == 0 ? std::string() : " (line " + std::to_string(line) + ")";
}

protocol::DroneCanTransport transportOf(app::EscTransport t) {
  return t == app::EscTransport::kFd ? protocol::DroneCanTransport::kFd
                                     : protocol::DroneCanTransport::kClassic;
}

/// Reads the [dronecan] table (its rows, then the per-thruster arrays and the checks between keys) and the
/// bus budget. The table may be absent (esc_protocol = "dronecan" with every default): then errors go on
/// "dronecan.<key>" of the top file.
class DroneCanCheck {
 public:
  DroneCanCheck(TomlReader* table, const toml::table* raw, const std::string& top_file,
                std::vector<ConfigError>& errors)
      : t_(table), raw_(raw), top_file_(top_file), errors_(&errors) {}

  /// The rows of kDroneCan (each row's result is kept for the checks between keys).
  void readRows(D& d) {
    if (t_ != nullptr) {
      readParams<D>(*t_, kDroneCan, d, row_ok_);
    }
  }

  /// The per-thruster arrays and the checks between keys. `thrusters`: the thruster file's count (0 when
  /// that file is in error: lengths are then not checked); `thrusters_file` for messages; `rate_hz` 0 when
  /// the loop rate is in error. `budget`: also check the bus budget (esc_protocol = "dronecan").
  void check(D& d, int thrusters, const std::string& thrusters_file, int rate_hz, bool budget) {
    const auto count = static_cast<std::size_t>(thrusters);
    const bool index_ok = readArray("esc_index", count, thrusters_file, d.esc_index, true);
    static_cast<void>(readArray("direction", count, thrusters_file, d.direction, false));
    const bool rate_ok = rowOk("status_rate_hz");
    if (rate_ok && rate_hz > 0 && d.status_rate_hz > static_cast<double>(rate_hz)) {
      report("status_rate_hz", "must not exceed the loop rate [loop] rate_hz = " + std::to_string(rate_hz) +
                                   " Hz, got " + formatNumber(d.status_rate_hz) + " Hz" +
                                   at("status_rate_hz"));
    }
    if (rate_ok && rowOk("status_timeout_s") && d.status_timeout_s != 0.0) {
      const double shortest = kMinMissedStatus / d.status_rate_hz;
      if (d.status_timeout_s < shortest) {
        const std::string two_reports = "2/status_rate_hz = 2/" + formatNumber(d.status_rate_hz) +
                                        " Hz = " + formatNumber(shortest) + " s";
        report("status_timeout_s", "must be 0 (not supervised) or at least two missed esc.Status reports, " +
                                       two_reports + ", got " + formatNumber(d.status_timeout_s) + " s" +
                                       at("status_timeout_s"));
      }
    }
    if (thrusters == 0 || !index_ok) {
      return;  // the ESC node IDs and the RawCommand length depend on a valid esc_index
    }
    const auto used = d.esc_index.begin() + thrusters;
    const int max_index = *std::max_element(d.esc_index.begin(), used);
    if (rowOk("esc_node_id_base")) {
      const int base = d.esc_node_id_base;
      if (base + max_index > kMaxNodeId) {
        report("esc_node_id_base", "esc_node_id_base + max(esc_index) = " + std::to_string(base) + " + " +
                                       std::to_string(max_index) + " = " + std::to_string(base + max_index) +
                                       " exceeds 127, the largest DroneCAN node ID" + at("esc_node_id_base"));
      } else if (rowOk("node_id") && d.node_id >= base &&
                 std::find(d.esc_index.begin(), used, static_cast<std::uint8_t>(d.node_id - base)) != used) {
        report("esc_node_id_base",
               "the ESC node IDs esc_node_id_base + esc_index include this controller's node_id = " +
                   std::to_string(d.node_id) + " (esc_index " + std::to_string(d.node_id - base) +
                   "); every node on the bus needs its own ID" + at("esc_node_id_base"));
      }
    }
    if (budget && rowOk("rate_divisor") && rowOk("transport") && rate_ok && rate_hz > 0) {
      checkBudget(d, thrusters, max_index, rate_hz);
    }
  }

  void finish() {
    if (t_ != nullptr) {
      t_->finish();
    }
  }

 private:
  void report(std::string_view key, std::string reason) {
    if (t_ != nullptr) {
      t_->error(key, std::move(reason));
    } else {
      errors_->push_back({top_file_, "dronecan." + std::string(key), std::move(reason)});
    }
  }

  /// The result of the kDroneCan row of `key` (true when the table is absent: the defaults hold).
  [[nodiscard]] bool rowOk(std::string_view key) const {
    for (std::size_t i = 0; i < kDroneCan.size(); ++i) {
      if (kDroneCan[i].key == key) {
        return row_ok_[i];
      }
    }
    return false;  // not a row: a programming error the tests would show
  }

  /// " (line N)" of a key written in the file, " (the default)" for one that is not.
  [[nodiscard]] std::string at(std::string_view key) const {
    return t_ != nullptr && t_->has(key) ? t_->lineOf(key) : std::string(" (the default)");
  }

  /// An optional array of integers, one per thruster (`count`; 0: not checked), into out[0 … count−1]:
  /// esc_index (`index`: each in [0, 19], distinct) or direction (each +1 or −1). False after an error.
  template <class T>
  bool readArray(std::string_view key, std::size_t count, const std::string& thrusters_file,
                 std::array<T, core::kMaxThrusters>& out, bool index) {
    if (t_ == nullptr) {
      return true;
    }
    t_->ignore(key);  // read here, from the raw table
    const toml::node* node = raw_->get(key);
    if (node == nullptr) {
      return true;  // the default: identity, all +1
    }
    const toml::array* arr = node->as_array();
    if (arr == nullptr) {
      t_->error(key,
                "expected an array of integers, one per thruster, got " + kindOf(*node) + lineText(*node));
      return false;
    }
    bool ok = arr->size() <= out.size();  // more than kMaxThrusters only with a broken thruster file
    if (count > 0 && arr->size() != count) {
      t_->error(key, "expected one entry per thruster: " + std::to_string(count) + " thrusters in " +
                         thrusters_file + ", got " + std::to_string(arr->size()) + " entr" +
                         (arr->size() == 1 ? "y" : "ies") + lineText(*node));
      ok = false;
    }
    std::vector<std::optional<std::int64_t>> values(arr->size());
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& element = *arr->get(i);
      const std::string element_key = std::string(key) + "[" + std::to_string(i) + "]";
      const auto* v = element.as_integer();
      if (v == nullptr) {
        t_->error(element_key, "expected an integer, got " + kindOf(element) + lineText(element));
        ok = false;
        continue;
      }
      const std::int64_t x = v->get();
      if (index && (x < 0 || x > kMaxEscIndex)) {
        t_->error(element_key, "must be in [0, " + std::to_string(kMaxEscIndex) +
                                   "] (RawCommand carries at most 20 commands), got " + std::to_string(x) +
                                   lineText(element));
        ok = false;
        continue;
      }
      if (!index && x != 1 && x != -1) {
        t_->error(element_key, "must be +1 or -1, got " + std::to_string(x) + lineText(element));
        ok = false;
        continue;
      }
      for (std::size_t j = 0; index && j < i; ++j) {
        if (values[j] == x) {
          t_->error(element_key, "duplicate esc_index " + std::to_string(x) + " (also " + std::string(key) +
                                     "[" + std::to_string(j) + "]): each thruster needs its own ESC" +
                                     lineText(element));
          ok = false;
          break;
        }
      }
      values[i] = x;
    }
    if (!ok) {
      return false;
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      out[i] = static_cast<T>(*values[i]);  // every element checked: in [0, 19] or ±1, inside T
    }
    return true;
  }

  void checkBudget(const D& d, int thrusters, int max_index, int rate_hz) {
    const auto traffic = [&](std::uint32_t divisor, app::EscTransport transport) {
      return protocol::DroneCanTraffic{static_cast<std::uint32_t>(max_index) + 1U,
                                       static_cast<double>(rate_hz) / static_cast<double>(divisor),
                                       static_cast<std::uint32_t>(thrusters), d.status_rate_hz,
                                       transportOf(transport)};
    };
    const protocol::DroneCanLoad load = protocol::droneCanBusLoad(traffic(d.rate_divisor, d.transport));
    if (load.total() <= protocol::kMaxBusLoad) {
      return;
    }
    const bool fd = d.transport == app::EscTransport::kFd;
    std::string fix;
    for (std::uint32_t n = d.rate_divisor + 1U; n <= static_cast<std::uint32_t>(kMaxRateDivisor); ++n) {
      if (protocol::droneCanBusLoad(traffic(n, d.transport)).total() <= protocol::kMaxBusLoad) {
        fix = "a larger rate_divisor (" + std::to_string(n) + " is the smallest that fits: RawCommand at " +
              hz(static_cast<double>(rate_hz) / n) + ")";
        break;
      }
    }
    if (fix.empty()) {
      fix = "a larger rate_divisor (none up to " + std::to_string(kMaxRateDivisor) + " fits)";
    }
    if (!fd) {
      const double with_fd =
          protocol::droneCanBusLoad(traffic(d.rate_divisor, app::EscTransport::kFd)).total();
      fix += " or transport = \"fd\" (" + percent(with_fd) + " at this divisor)";
    }
    fix += ", or a lower status_rate_hz";
    report("rate_divisor", "worst-case bus load " + percent(load.total()) + " exceeds the budget of " +
                               percent(protocol::kMaxBusLoad) +
                               " of the bus (docs/protocol.md §6): RawCommand of " +
                               std::to_string(max_index + 1) + " commands at " +
                               hz(static_cast<double>(rate_hz) / d.rate_divisor) + " on " +
                               (fd ? "CAN FD " : "classic CAN ") + percent(load.raw_command) +
                               ", esc.Status of " + std::to_string(thrusters) + " ESCs at " +
                               hz(d.status_rate_hz) + " " + percent(load.esc_status) +
                               ", this project's own frames " + percent(load.own_schedule) + "; use " + fix +
                               "; got rate_divisor = " + std::to_string(d.rate_divisor) + at("rate_divisor"));
  }

  TomlReader* t_;
  const toml::table* raw_;
  std::string top_file_;
  std::vector<ConfigError>* errors_;
  std::array<bool, kDroneCan.size()> row_ok_{true, true, true, true, true, true, true, true, true};
};

}  // namespace

app::ControllerNodeConfig FirmwareConfig::nodeConfig(LoopTiming t) const {
  app::ControllerNodeConfig c;
  const bool lock = t == LoopTiming::kLockStep;
  c.lock_step = lock;
  c.supervisor.nav_timeout_ns = toNs(lock ? lock_step_nav_timeout_s : nav_timeout_s);
  c.supervisor.stall_timeout_ns = toNs(lock ? lock_step_stall_timeout_s : stall_timeout_s);
  c.supervisor.boot_fresh_samples = boot_fresh_samples;
  c.supervisor.envelope = envelope;
  c.nav_gate = nav_gate;
  c.status_every = status_every;
  c.period_ns = toNs(periodS());  // lock-step ESC supervision time = NavTick · period
  return c;
}

Loaded<FirmwareConfig> loadFirmware(const std::string& path) {
  std::vector<ConfigError> errors;
  FirmwareConfig fw;
  fw.file = path;
  const std::optional<toml::table> doc = parseTomlFileWithIncludes(path, errors);
  if (!doc) {
    return Loaded<FirmwareConfig>::failure(std::move(errors));
  }
  TomlReader root(*doc, path, "", errors);
  // Where each named file and the rate were written (an included file, or this one).
  std::array<std::string, 3> named_in{path, path, path};
  std::optional<LoopPeriod> loop;
  std::array<std::string, 2> safety_at{path, path};  // files of nav_timeout_s, stall_timeout_s
  std::array<std::string, 2> safety_line;            // " (line N)" of them
  bool protocol_known = true;                        // [can] esc_protocol absent or valid
  std::string protocol_at = " (the default)";        // where esc_protocol was written
  for (const SectionOf& s : kSections) {
    std::optional<TomlReader> t = root.table(s.name, s.presence);
    if (!t) {
      continue;
    }
    std::array<bool, 5> ok{};
    readParams(*t, s.rows, fw, ok);
    if (s.name == "firmware") {
      named_in = {t->sourceOf("controller"), t->sourceOf("thrusters"), t->sourceOf("trajectory")};
    } else if (s.name == "can") {
      if (ok[0] && fw.can_interface.size() > kMaxInterfaceName) {
        t->error("interface", "longer than 15 characters (Linux IFNAMSIZ)" + t->lineOf("interface"));
      }
      protocol_known = ok[1];
      if (t->has("esc_protocol")) {
        protocol_at = " in " + t->sourceOf("esc_protocol") + t->lineOf("esc_protocol");
      }
    } else if (s.name == "safety") {
      safety_at = {t->sourceOf("nav_timeout_s"), t->sourceOf("stall_timeout_s")};
      safety_line = {t->lineOf("nav_timeout_s"), t->lineOf("stall_timeout_s")};
    } else if (s.name == "loop" && ok[0] && t->has("rate_hz")) {
      loop = LoopPeriod{periodOfRate(fw.rate_hz), "loop.rate_hz = " + std::to_string(fw.rate_hz) + " in " +
                                                      t->sourceOf("rate_hz") + t->lineOf("rate_hz")};
    }
    t->finish();
  }
  // [dronecan]: only with esc_protocol = "dronecan" (with an unknown esc_protocol it is still checked).
  const bool dronecan = fw.esc.protocol == app::EscProtocol::kDroneCan && protocol_known;
  std::optional<TomlReader> dronecan_table = root.table("dronecan", Presence::kOptional);
  if (dronecan_table && protocol_known && !dronecan) {
    root.error("dronecan",
               "the [dronecan] table is only allowed with can.esc_protocol = \"dronecan\", but "
               "esc_protocol is \"auv\"" +
                   protocol_at + ": set esc_protocol = \"dronecan\" or remove the table" +
                   root.lineOf("dronecan"));
    dronecan_table.reset();  // refused as a whole: its keys are not read
  }
  const toml::node* dronecan_node = doc->get("dronecan");
  DroneCanCheck dronecan_check(dronecan_table ? &*dronecan_table : nullptr,
                               dronecan_node != nullptr ? dronecan_node->as_table() : nullptr, path, errors);
  dronecan_check.readRows(fw.esc.dronecan);
  if (std::optional<TomlReader> env = root.table("envelope", Presence::kOptional)) {
    std::array<bool, kEnvelope.size()> ok{};
    readParams<E>(*env, kEnvelope, fw.envelope, ok);
    if (ok[2] && ok[3] && env->has("min_depth_m") && env->has("max_depth_m") &&
        !(fw.envelope.min_depth_m < fw.envelope.max_depth_m)) {
      env->error("min_depth_m", "must be less than max_depth_m = " + formatNumber(fw.envelope.max_depth_m) +
                                    " (in " + env->sourceOf("max_depth_m") + env->lineOf("max_depth_m") +
                                    "), got " + formatNumber(fw.envelope.min_depth_m) +
                                    env->lineOf("min_depth_m"));
    }
    env->finish();
  }
  if (std::optional<TomlReader> nav = root.table("navigation", Presence::kOptional)) {
    readParams<G>(*nav, kNavigation, fw.nav_gate);
    nav->finish();
  }
  root.finish();

  const LoopPeriod* period = loop ? &*loop : nullptr;
  int thruster_count = 0;  // 0 while the thruster file is missing or in error
  if (!fw.controller_file.empty()) {
    fw.controller_file = resolveBeside(named_in[0], fw.controller_file);
    takeNamedFile(loadController(fw.controller_file, period), fw.core.controller, errors, path,
                  "firmware.controller", fw.controller_file);
  }
  if (!fw.trajectory_file.empty()) {
    fw.trajectory_file = resolveBeside(named_in[2], fw.trajectory_file);
    takeNamedFile(loadTrajectory(fw.trajectory_file, period), fw.core.reference, errors, path,
                  "firmware.trajectory", fw.trajectory_file);
  }
  if (!fw.thrusters_file.empty()) {
    fw.thrusters_file = resolveBeside(named_in[1], fw.thrusters_file);
    ThrusterConfig tc;
    if (takeNamedFile(loadThrusters(fw.thrusters_file, period), tc, errors, path, "firmware.thrusters",
                      fw.thrusters_file)) {
      fw.core.thrusters = tc.layout;
      fw.core.allocation = tc.allocation;
      thruster_count = tc.layout.count;
    }
  }
  if (dronecan || dronecan_table) {
    dronecan_check.check(fw.esc.dronecan, thruster_count, fw.thrusters_file, loop ? fw.rate_hz : 0, dronecan);
  }
  dronecan_check.finish();
  if (errors.empty() && loop) {
    // The supervisor's bounds must leave room for at least one period, or every tick would be a fault.
    const double dt = loop->dt_s;
    const std::string bound =
        "must be longer than the loop period 1/rate_hz = " + formatNumber(dt) + " s, got ";
    if (fw.nav_timeout_s <= dt) {
      errors.push_back(
          {safety_at[0], "safety.nav_timeout_s", bound + formatNumber(fw.nav_timeout_s) + safety_line[0]});
    }
    if (fw.stall_timeout_s <= dt) {
      errors.push_back({safety_at[1], "safety.stall_timeout_s",
                        bound + formatNumber(fw.stall_timeout_s) + safety_line[1]});
    }
  }
  return Loaded<FirmwareConfig>::fromParts(std::move(fw), std::move(errors));
}

void printFirmwareSchema(std::ostream& out) {
  const F d{};
  printSection<F>(out, "Top level", "", kRoot, d);
  for (const SectionOf& s : kSections) {
    const std::string title = "`[" + std::string(s.name) + "]`" +
                              (s.presence == Presence::kRequired ? " (required)" : " (optional)");
    printSection<F>(out, title, s.doc, s.rows, d);
    if (s.name == "safety") {
      printSection<E>(
          out, "`[envelope]` (optional)",
          "The vehicle envelope: bounds on the accepted navigation sample (app::VehicleEnvelope, "
          "docs/architecture.md §7). Outside it the supervisor faults when armed (zero thrust on "
          "that tick) and refuses to arm (reason Envelope). An absent key is not checked; without "
          "the table the envelope is off.",
          kEnvelope, d.envelope);
      printSection<G>(
          out, "`[navigation]` (optional)",
          "The navigation plausibility gate (app::NavPlausibility, docs/architecture.md §7): each "
          "NavState sample is compared with the last accepted one; a rejected sample is counted, "
          "reported as NavInvalid and not used, and navigation that stays implausible goes stale "
          "(fault when armed). Bounds are per sample and scale with the samples between the two. "
          "An absent key is not checked; without the table the gate is off.",
          kNavigation, d.nav_gate);
    }
    if (s.name == "can") {
      printSection<D>(
          out, "`[dronecan]` (optional, only with `esc_protocol = \"dronecan\"`)",
          "The DroneCAN ESC wiring (docs/dronecan.md). The arrays have one entry per thruster of "
          "the firmware's thruster file. Refused when the worst-case bus load of RawCommand, every "
          "ESC's esc.Status and this project's own frames exceeds 50 % of the bus "
          "(firmware/protocol/DroneCanBusLoad.hpp, docs/configuration.md §6).",
          kDroneCan, d.esc.dronecan);
    }
  }
}

}  // namespace auv::config
