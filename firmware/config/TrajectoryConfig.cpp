// TrajectoryConfig.cpp — TOML → core::ReferenceParams (schema in the header).
#include "config/TrajectoryConfig.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "config/TomlFile.hpp"

namespace auv::config {
namespace {

constexpr std::array<EnumName<core::ReferenceMode>, 3> kModeNames{{
    {"hold", core::ReferenceMode::kHold},
    {"square_wave", core::ReferenceMode::kSquareWave},
    {"waypoints", core::ReferenceMode::kWaypoints},
}};

constexpr double kHalfPi = std::numbers::pi / 2.0;  //!< ZYX Euler singularity at θ = ±π/2 [rad]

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

void readFilter(TomlReader& root, core::ReferenceParams& p) {
  std::optional<TomlReader> t = root.table("filter", Presence::kRequired);
  if (!t) {
    return;
  }
  t->readVector("bandwidth_rad_s", p.filter.bandwidth_rad_s, Presence::kRequired, NumberCheck::positive());
  t->finish();
}

void readHold(TomlReader& root, core::ReferenceParams& p, bool mode_ok) {
  std::optional<TomlReader> t =
      root.table("hold", requiredIf(mode_ok && p.mode == core::ReferenceMode::kHold));
  if (!t) {
    return;
  }
  if (t->readVector("eta", p.hold_eta, Presence::kRequired)) {
    checkPitch(*t, "eta", p.hold_eta(core::kPitch));
  }
  t->finish();
}

void readSquareWave(TomlReader& root, core::ReferenceParams& p, bool mode_ok) {
  std::optional<TomlReader> t =
      root.table("square_wave", requiredIf(mode_ok && p.mode == core::ReferenceMode::kSquareWave));
  if (!t) {
    return;
  }
  core::SquareWaveParams& s = p.square;
  bool ok = t->readVector("amplitude", s.amplitude, Presence::kRequired, NumberCheck::nonNegative());
  t->readVector("period_s", s.period_s, Presence::kRequired, NumberCheck::positive());
  t->readVector("phase_s", s.phase_s, Presence::kOptional);
  ok = t->readVector("offset", s.offset, Presence::kOptional) && ok;
  if (ok) {
    const double extreme = std::abs(s.offset(core::kPitch)) + s.amplitude(core::kPitch);
    if (!(extreme < kHalfPi)) {
      t->error("amplitude",
               "pitch |offset| + amplitude must stay below pi/2 rad (ZYX Euler singularity); got " +
                   formatNumber(extreme) + " rad" + t->lineOf("amplitude"));
    }
  }
  t->finish();
}

void readWaypoints(TomlReader& root, core::ReferenceParams& p, bool mode_ok) {
  std::optional<TomlReader> t =
      root.table("waypoints", requiredIf(mode_ok && p.mode == core::ReferenceMode::kWaypoints));
  if (!t) {
    return;
  }
  core::WaypointListParams& w = p.waypoints;
  t->readBool("loop", w.loop, Presence::kOptional);
  std::vector<TomlReader> points =
      t->tableArray("point", Presence::kRequired, 1, static_cast<std::size_t>(core::kMaxWaypoints));
  for (std::size_t i = 0; i < points.size(); ++i) {
    core::Waypoint& wp = w.points[i];
    if (points[i].readVector("eta", wp.eta, Presence::kRequired)) {
      checkPitch(points[i], "eta", wp.eta(core::kPitch));
    }
    points[i].readDouble("dwell_s", wp.dwell_s, Presence::kRequired, NumberCheck::positive());
    points[i].finish();
  }
  w.count = static_cast<int>(points.size());
  t->finish();
}

}  // namespace

void readTrajectoryConfig(TomlReader& reader, core::ReferenceParams& out) {
  // When the mode itself is missing or misspelt, no mode section is demanded (one error, not two).
  const bool mode_ok =
      reader.readEnum("mode", out.mode, Presence::kRequired, kModeNames) && reader.has("mode");
  reader.readDouble("dt_s", out.dt_s, Presence::kOptional, NumberCheck::leftOpen(0.0, kMaxReferenceStep_s));
  readFilter(reader, out);
  readHold(reader, out, mode_ok);
  readSquareWave(reader, out, mode_ok);
  readWaypoints(reader, out, mode_ok);
  reader.finish();
}

Loaded<core::ReferenceParams> loadTrajectory(const std::string& path) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<core::ReferenceParams>::failure(std::move(errors));
  }
  core::ReferenceParams params{};
  TomlReader root(*doc, path, "", errors);
  readTrajectoryConfig(root, params);
  return Loaded<core::ReferenceParams>::fromParts(params, std::move(errors));
}

}  // namespace auv::config
