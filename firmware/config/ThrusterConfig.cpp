// ThrusterConfig.cpp — TOML → thruster layout + allocation settings, with the rank-6 check on B.
#include "config/ThrusterConfig.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "config/TomlFile.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::config {
namespace {

constexpr std::array<EnumName<core::ThrustCurveKind>, 2> kCurveNames{{
    {"quadratic", core::ThrustCurveKind::kQuadratic},
    {"t200", core::ThrustCurveKind::kT200},
}};

void readThruster(TomlReader& t, core::ThrusterParams& p, std::string& name) {
  t.readString("name", name, Presence::kRequired);
  t.readVector("position_m", p.position_m, Presence::kRequired);
  t.readUnitVector3("direction", p.direction, Presence::kRequired);
  double sign = p.direction_sign;
  if (t.readDouble("direction_sign", sign, Presence::kRequired)) {
    if (sign == 1.0 || sign == -1.0) {
      p.direction_sign = sign;
    } else {
      t.error("direction_sign", "must be +1 or -1, got " + formatNumber(sign) + t.lineOf("direction_sign"));
    }
  }
  t.readDouble("max_forward_thrust_n", p.max_forward_thrust_n, Presence::kRequired, NumberCheck::positive());
  t.readDouble("max_reverse_thrust_n", p.max_reverse_thrust_n, Presence::kRequired, NumberCheck::positive());
  t.readDouble("deadband_command", p.deadband_command, Presence::kRequired, NumberCheck::halfOpen(0.0, 1.0));
  t.readDouble("rate_limit_n_per_s", p.rate_limit_n_per_s, Presence::kRequired, NumberCheck::nonNegative());
  t.readEnum("curve", p.curve, Presence::kRequired, kCurveNames);
  t.finish();
}

/// `count` = number of thrusters the weights must match; 0 when the [[thruster]] list itself is broken.
void readAllocation(TomlReader& root, int count, core::AllocationParams& a) {
  std::optional<TomlReader> t = root.table("allocation", Presence::kOptional);
  if (!t) {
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
  t->readInt("max_redistribution_iterations", a.max_redistribution_iterations, Presence::kOptional, 1,
             core::kMaxThrusters);
  t->readDouble("dt_s", a.dt_s, Presence::kOptional, NumberCheck::leftOpen(0.0, kMaxAllocationStep_s));
  t->readDouble("characteristic_length_m", a.characteristic_length_m, Presence::kOptional,
                NumberCheck::nonNegative());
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

void readThrusterConfig(TomlReader& reader, ThrusterConfig& out) {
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

  readAllocation(reader, list_shape_ok ? count : 0, out.allocation);
  // Rank only means something for a list that read cleanly.
  if (reader.errorCount() == errors_before && count > 0) {
    checkRank(reader, out.layout);
  }
  reader.finish();
}

Loaded<ThrusterConfig> loadThrusters(const std::string& path) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<ThrusterConfig>::failure(std::move(errors));
  }
  ThrusterConfig cfg{};
  TomlReader root(*doc, path, "", errors);
  readThrusterConfig(root, cfg);
  return Loaded<ThrusterConfig>::fromParts(std::move(cfg), std::move(errors));
}

}  // namespace auv::config
