// ThrusterConfig.cpp — TOML → thruster layout + allocation settings: one parameter table per section
// (ParamTable.hpp), then the checks between keys (unique names, ±1 signs, weights per thruster, rank 6 of B).
#include "config/ThrusterConfig.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "config/ParamTable.hpp"
#include "config/TomlFile.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::config {
namespace {

static_assert(core::kMaxThrusters == 8, "the [[thruster]] heading of the schema states the capacity");

constexpr std::array<EnumName<core::ThrustCurveKind>, 2> kCurveNames{{
    {"quadratic", core::ThrustCurveKind::kQuadratic},
    {"t200", core::ThrustCurveKind::kT200},
}};

using T = core::ThrusterParams;
using A = core::AllocationParams;

constexpr std::array<Param<T>, 9> kThruster{{
    documented<T>("name", ParamKind::kString, Presence::kRequired, "", "name used in logs",
                  "non-empty, unique in the file"),
    numbers<&T::position_m>("position_m", Presence::kRequired, NumberCheck::anyFinite(), "m",
                            "[x, y, z] body FRD about CO"),
    unitVector3<&T::direction>("direction", Presence::kRequired,
                               "thrust direction for a positive command; a non-unit vector is rejected as a "
                               "probable typo, not normalised"),
    withRangeNote(number<&T::direction_sign>("direction_sign", Presence::kRequired, NumberCheck::anyFinite(),
                                             "-", "propeller handedness / wiring"),
                  "+1 or -1"),
    number<&T::max_forward_thrust_n>("max_forward_thrust_n", Presence::kRequired, NumberCheck::positive(),
                                     "N", "thrust at command +1"),
    number<&T::max_reverse_thrust_n>("max_reverse_thrust_n", Presence::kRequired, NumberCheck::positive(),
                                     "N", "|thrust| at command -1"),
    number<&T::deadband_command>("deadband_command", Presence::kRequired, NumberCheck::halfOpen(0.0, 1.0),
                                 "-", "|command| up to this gives no thrust"),
    number<&T::rate_limit_n_per_s>("rate_limit_n_per_s", Presence::kRequired, NumberCheck::nonNegative(),
                                   "N/s", "largest |dT/dt|; 0 = unlimited"),
    choice<&T::curve, kCurveNames>("curve", Presence::kRequired, "thrust curve: command → thrust"),
}};

constexpr std::array<Param<A>, 4> kAllocation{{
    documented<A>("weights", ParamKind::kNumbers, Presence::kOptional, "-",
                  "cost weights w_i of Σ w_i f_i², one per thruster; default all 1",
                  "one per [[thruster]], each > 0"),
    integer<&A::max_redistribution_iterations>("max_redistribution_iterations", Presence::kOptional, 1,
                                               core::kMaxThrusters, "-", "bound of the redistribution loop"),
    number<&A::dt_s>("dt_s", Presence::kOptional, NumberCheck::leftOpen(0.0, kMaxAllocationStep_s), "s",
                     "step of the rate limit; through a firmware file it is 1/[loop] rate_hz (leave it out; "
                     "if given it must be equal)"),
    number<&A::characteristic_length_m>("characteristic_length_m", Presence::kOptional,
                                        NumberCheck::nonNegative(), "m",
                                        "lever arm of the wrench-direction metric; 0 = RMS lever arm"),
}};

void readThruster(TomlReader& t, core::ThrusterParams& p, std::string& name) {
  t.readString("name", name, Presence::kRequired);
  std::array<bool, kThruster.size()> ok{};
  readParams<T>(t, kThruster, p, ok);
  if (ok[3] && t.has("direction_sign") && p.direction_sign != 1.0 && p.direction_sign != -1.0) {
    t.error("direction_sign",
            "must be +1 or -1, got " + formatNumber(p.direction_sign) + t.lineOf("direction_sign"));
  }
  t.finish();
}

/// `count` = number of thrusters the weights must match; 0 when the [[thruster]] list itself is broken.
void readAllocation(TomlReader& root, int count, core::AllocationParams& a, const LoopPeriod* loop) {
  std::optional<TomlReader> t = root.table("allocation", Presence::kOptional);
  if (!t) {
    if (loop != nullptr) {
      a.dt_s = loop->dt_s;
    }
    return;
  }
  if (count > 0) {
    std::array<double, core::kMaxThrusters> w{};
    const bool present = t->has("weights");
    if (t->readNumbers("weights", w.data(), count, Presence::kOptional, NumberCheck::positive()) && present) {
      for (int i = 0; i < count; ++i) {
        a.weights(i) = w[static_cast<std::size_t>(i)];
      }
    }
  } else {
    t->ignore("weights");  // its size cannot be checked against a broken [[thruster]] list (already an error)
  }
  readParams<A>(*t, kAllocation, a);
  applyLoopPeriod(*t, loop, a.dt_s);
  t->finish();
}

/// Error on key "thruster" when rank(B) < 6, with the singular values so a user sees what is missing.
void checkRank(TomlReader& root, const core::ThrusterLayout& layout) {
  const core::EffectivenessMatrix b = core::buildEffectiveness(layout);
  const int rank = core::effectivenessRank(b, core::firstThrustersMask(layout.count));
  if (rank >= core::kDof) {
    return;
  }
  const Eigen::JacobiSVD<core::EffectivenessMatrix> svd(b);
  std::string sv;
  for (int i = 0; i < core::kDof; ++i) {
    sv += (i == 0 ? "" : ", ") + formatNumber(svd.singularValues()(i));
  }
  root.error("thruster", "effectiveness matrix has rank " + std::to_string(rank) + " < 6 with " +
                             std::to_string(layout.count) + (layout.count == 1 ? " thruster" : " thrusters") +
                             ": some wrench directions cannot be produced (singular values " + sv +
                             "; relative tolerance " + formatNumber(core::kEffectivenessRankTolerance) + ")");
}

}  // namespace

void readThrusterConfig(TomlReader& reader, ThrusterConfig& out, const LoopPeriod* loop) {
  const std::size_t errors_before = reader.errorCount();
  std::vector<TomlReader> entries =
      reader.tableArray("thruster", Presence::kRequired, 1, static_cast<std::size_t>(core::kMaxThrusters));
  const bool list_shape_ok = reader.errorCount() == errors_before;  // present, array of tables, 1 … max
  const int count = static_cast<int>(entries.size());
  for (int i = 0; i < count; ++i) {
    const auto slot = static_cast<std::size_t>(i);
    readThruster(entries[slot], out.layout.thrusters[slot], out.names[slot]);
  }
  out.layout.count = count;

  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < i; ++j) {
      const std::string& name = out.names[static_cast<std::size_t>(i)];
      if (!name.empty() && name == out.names[static_cast<std::size_t>(j)]) {
        entries[static_cast<std::size_t>(i)].error(
            "name", "duplicate thruster name \"" + name + "\" (also thruster[" + std::to_string(j) + "])" +
                        entries[static_cast<std::size_t>(i)].lineOf("name"));
      }
    }
  }

  readAllocation(reader, list_shape_ok ? count : 0, out.allocation, loop);
  // Rank only means something for a list that read cleanly.
  if (reader.errorCount() == errors_before && count > 0) {
    checkRank(reader, out.layout);
  }
  reader.finish();
}

Loaded<ThrusterConfig> loadThrusters(const std::string& path, const LoopPeriod* loop) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<ThrusterConfig>::failure(std::move(errors));
  }
  ThrusterConfig cfg{};
  TomlReader root(*doc, path, "", errors);
  readThrusterConfig(root, cfg, loop);
  return Loaded<ThrusterConfig>::fromParts(std::move(cfg), std::move(errors));
}

void printThrusterSchema(std::ostream& out) {
  printSection<T>(
      out, "`[[thruster]]` (1 to 8 entries)",
      "Frame: body FRD (x forward, y starboard, z down), positions about the body-frame origin CO.",
      kThruster, core::ThrusterParams{});
  printSection<A>(out, "`[allocation]` (optional)", "", kAllocation, core::AllocationParams{});
}

}  // namespace auv::config
