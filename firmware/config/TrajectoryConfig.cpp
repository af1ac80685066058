// TrajectoryConfig.cpp — TOML → core::ReferenceParams: one parameter table per section (ParamTable.hpp);
// the mode-dependent presence and the pitch limits are checked here, after the tables are read.
#include "config/TrajectoryConfig.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "config/ParamTable.hpp"
#include "config/TomlFile.hpp"

namespace auv::config {
namespace {

using R = core::ReferenceParams;
using Sq = core::SquareWaveParams;
using Wl = core::WaypointListParams;
using Wp = core::Waypoint;
using Fi = core::ReferenceFilterParams;

constexpr std::array<EnumName<core::ReferenceMode>, 3> kModeNames{{
    {"hold", core::ReferenceMode::kHold},
    {"square_wave", core::ReferenceMode::kSquareWave},
    {"waypoints", core::ReferenceMode::kWaypoints},
}};

constexpr double kHalfPi = std::numbers::pi / 2.0;  //!< ZYX Euler singularity at θ = ±π/2 [rad]

constexpr std::string_view kPose = "m (x, y, z), rad (φ, θ, ψ)";

constexpr std::array<Param<R>, 2> kRoot{{
    choice<&R::mode, kModeNames>("mode", Presence::kRequired,
                                 "which reference: a held pose, a per-DOF square wave or a waypoint list"),
    number<&R::dt_s>("dt_s", Presence::kOptional, NumberCheck::leftOpen(0.0, kMaxReferenceStep_s), "s",
                     "generator step; through a firmware file it is 1/[loop] rate_hz (leave it out; if "
                     "given it must be equal)"),
}};

constexpr std::array<Param<Fi>, 1> kFilter{{
    numbers<&Fi::bandwidth_rad_s>("bandwidth_rad_s", Presence::kRequired, NumberCheck::positive(), "rad/s",
                                  "ω of the critically damped filter ω³/(s+ω)³, per DOF"),
}};

constexpr std::array<Param<R>, 1> kHold{{
    withRangeNote(numbers<&R::hold_eta>("eta", Presence::kRequired, NumberCheck::anyFinite(), kPose,
                                        "the pose to hold [x y z φ θ ψ]"),
                  "each finite; |θ| < π/2"),
}};

constexpr std::array<Param<Sq>, 4> kSquareWave{{
    withRangeNote(numbers<&Sq::amplitude>("amplitude", Presence::kRequired, NumberCheck::nonNegative(), kPose,
                                          "half peak-to-peak, per DOF"),
                  "each >= 0; |offset_θ| + amplitude_θ < π/2"),
    numbers<&Sq::period_s>("period_s", Presence::kRequired, NumberCheck::positive(), "s",
                           "full period, per DOF"),
    numbers<&Sq::phase_s>("phase_s", Presence::kOptional, NumberCheck::anyFinite(), "s",
                          "time shift, per DOF"),
    numbers<&Sq::offset>("offset", Presence::kOptional, NumberCheck::anyFinite(), kPose,
                         "level the wave is centred on, per DOF"),
}};

constexpr std::array<Param<Wl>, 2> kWaypoints{{
    boolean<&Wl::loop>("loop", Presence::kOptional, "start again with the first point after the last"),
    documented<Wl>("point", ParamKind::kTables, Presence::kRequired, "",
                   "the targets in order: [[waypoints.point]] tables (next section)", "1 to 32 tables"),
}};
static_assert(core::kMaxWaypoints == 32, "the range note of waypoints.point states the capacity");

constexpr std::array<Param<Wp>, 2> kPoint{{
    withRangeNote(numbers<&Wp::eta>("eta", Presence::kRequired, NumberCheck::anyFinite(), kPose,
                                    "target pose [x y z φ θ ψ]"),
                  "each finite; |θ| < π/2"),
    number<&Wp::dwell_s>("dwell_s", Presence::kRequired, NumberCheck::positive(), "s",
                         "how long this target is the filter input"),
}};

Presence requiredIf(bool condition) {
  return condition ? Presence::kRequired : Presence::kOptional;
}

/// Error when a pitch target reaches the Euler singularity.
void checkPitch(TomlReader& t, std::string_view key, double pitch_rad) {
  if (!(std::abs(pitch_rad) < kHalfPi)) {
    t.error(key, "pitch (element 4) must stay inside (-pi/2, pi/2) rad, the ZYX Euler singularity; got " +
                     formatNumber(pitch_rad) + " rad" + t.lineOf(key));
  }
}

void readHold(TomlReader& root, R& p, bool mode_ok) {
  std::optional<TomlReader> t =
      root.table("hold", requiredIf(mode_ok && p.mode == core::ReferenceMode::kHold));
  if (!t) {
    return;
  }
  if (readParams<R>(*t, kHold, p)) {
    checkPitch(*t, "eta", p.hold_eta(core::kPitch));
  }
  t->finish();
}

void readSquareWave(TomlReader& root, R& p, bool mode_ok) {
  std::optional<TomlReader> t =
      root.table("square_wave", requiredIf(mode_ok && p.mode == core::ReferenceMode::kSquareWave));
  if (!t) {
    return;
  }
  Sq& s = p.square;
  std::array<bool, kSquareWave.size()> ok{};
  readParams<Sq>(*t, kSquareWave, s, ok);
  if (ok[0] && ok[3]) {  // amplitude and offset
    const double extreme = std::abs(s.offset(core::kPitch)) + s.amplitude(core::kPitch);
    if (!(extreme < kHalfPi)) {
      t->error("amplitude",
               "pitch |offset| + amplitude must stay below pi/2 rad (ZYX Euler singularity); got " +
                   formatNumber(extreme) + " rad" + t->lineOf("amplitude"));
    }
  }
  t->finish();
}

void readWaypoints(TomlReader& root, R& p, bool mode_ok) {
  std::optional<TomlReader> t =
      root.table("waypoints", requiredIf(mode_ok && p.mode == core::ReferenceMode::kWaypoints));
  if (!t) {
    return;
  }
  Wl& w = p.waypoints;
  readParams<Wl>(*t, kWaypoints, w);
  std::vector<TomlReader> points =
      t->tableArray("point", Presence::kRequired, 1, static_cast<std::size_t>(core::kMaxWaypoints));
  for (std::size_t i = 0; i < points.size(); ++i) {
    Wp& wp = w.points[i];
    std::array<bool, kPoint.size()> ok{};
    readParams<Wp>(points[i], kPoint, wp, ok);
    if (ok[0]) {
      checkPitch(points[i], "eta", wp.eta(core::kPitch));
    }
    points[i].finish();
  }
  w.count = static_cast<int>(points.size());
  t->finish();
}

}  // namespace

void readTrajectoryConfig(TomlReader& reader, core::ReferenceParams& out, const LoopPeriod* loop) {
  // When the mode itself is missing or misspelt, no mode section is demanded (one error, not two).
  const bool mode_ok = kRoot[0].read(reader, kRoot[0], out) && reader.has("mode");
  readParams<R>(reader, std::span(kRoot).subspan(1), out);
  applyLoopPeriod(reader, loop, out.dt_s);
  if (std::optional<TomlReader> t = reader.table("filter", Presence::kRequired)) {
    readParams<Fi>(*t, kFilter, out.filter);
    t->finish();
  }
  readHold(reader, out, mode_ok);
  readSquareWave(reader, out, mode_ok);
  readWaypoints(reader, out, mode_ok);
  reader.finish();
}

Loaded<core::ReferenceParams> loadTrajectory(const std::string& path, const LoopPeriod* loop) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<core::ReferenceParams>::failure(std::move(errors));
  }
  core::ReferenceParams params{};
  TomlReader root(*doc, path, "", errors);
  readTrajectoryConfig(root, params, loop);
  return Loaded<core::ReferenceParams>::fromParts(params, std::move(errors));
}

void printTrajectorySchema(std::ostream& out) {
  const R d{};
  printSection<R>(out, "Top level", "", kRoot, d);
  printSection<Fi>(out, "`[filter]` (required)", "", kFilter, d.filter);
  printSection<R>(out, "`[hold]` (required when mode = \"hold\")", "", kHold, d);
  printSection<Sq>(out, "`[square_wave]` (required when mode = \"square_wave\")",
                   "Each DOF: level = offset + amplitude · (+1 on the first half period, −1 on the second), "
                   "then the filter.",
                   kSquareWave, d.square);
  printSection<Wl>(out, "`[waypoints]` (required when mode = \"waypoints\")", "", kWaypoints, d.waypoints);
  printSection<Wp>(out, "`[[waypoints.point]]` (1 to 32 entries)", "", kPoint, core::Waypoint{});
}

}  // namespace auv::config
