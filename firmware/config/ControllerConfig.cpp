// ControllerConfig.cpp — TOML → core::NnControllerParams with every field checked (schema in the header).
#include "config/ControllerConfig.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "config/TomlFile.hpp"

namespace auv::config {
namespace {

constexpr std::array<EnumName<core::ControllerMode>, 2> kModeNames{{
    {"nn", core::ControllerMode::kNn},
    {"pd", core::ControllerMode::kPd},
}};

struct InputBlock {
  std::string_view key;
  int offset;
};

/// The five blocks of the NN input x, paper eq. (30), in order.
constexpr std::array<InputBlock, 5> kInputBlocks{{
    {"eta_d_dot", core::kNnBlockEtaDDot},
    {"eta_d_ddot", core::kNnBlockEtaDDdot},
    {"eta_d", core::kNnBlockEtaD},
    {"eta_dot", core::kNnBlockEtaDot},
    {"eta", core::kNnBlockEta},
}};

constexpr int kMaxHiddenUnitsInFile = 1 << 20;  //!< range accepted by the reader before the == check

void readGains(TomlReader& root, core::NnControllerParams& p) {
  std::optional<TomlReader> t = root.table("gains", Presence::kRequired);
  if (!t) {
    return;
  }
  t->readVector("kv", p.kv, Presence::kRequired, NumberCheck::positive());
  t->readVector("lambda", p.lambda, Presence::kRequired, NumberCheck::positive());
  t->readVector("inertia_scale", p.inertia_scale, Presence::kOptional, NumberCheck::positive());
  t->finish();
}

void readTuning(TomlReader& root, core::NnControllerParams& p) {
  std::optional<TomlReader> t = root.table("tuning", Presence::kRequired);
  if (!t) {
    return;
  }
  t->readDouble("f_gain", p.f_gain, Presence::kRequired, NumberCheck::positive());
  t->readDouble("g_gain", p.g_gain, Presence::kRequired, NumberCheck::positive());
  t->readDouble("kappa", p.kappa, Presence::kRequired, NumberCheck::nonNegative());
  t->readDouble("adaptation_hold_shortfall", p.adaptation_hold_shortfall, Presence::kOptional,
                NumberCheck::nonNegative());
  t->finish();
}

void readRobust(TomlReader& root, core::NnControllerParams& p) {
  std::optional<TomlReader> t = root.table("robust", Presence::kRequired);
  if (!t) {
    return;
  }
  t->readDouble("kz", p.kz, Presence::kRequired, NumberCheck::nonNegative());
  t->readDouble("z_bound", p.z_bound, Presence::kRequired, NumberCheck::nonNegative());
  t->readDouble("weight_norm_limit", p.weight_norm_limit, Presence::kOptional, NumberCheck::nonNegative());
  t->finish();
}

void readInputScale(TomlReader& root, core::NnControllerParams& p) {
  std::optional<TomlReader> t = root.table("input_scale", Presence::kOptional);
  if (!t) {
    return;
  }
  for (const InputBlock& block : kInputBlocks) {
    core::Vector6 v = p.input_scale.segment<core::kDof>(block.offset);
    if (t->readVector(block.key, v, Presence::kOptional, NumberCheck::nonNegative())) {
      p.input_scale.segment<core::kDof>(block.offset) = v;
    }
  }
  t->finish();
}

/// True when the [init] table was read without error (so the symmetry cross-check is meaningful).
bool readInit(TomlReader& root, core::NnControllerParams& p) {
  std::optional<TomlReader> t = root.table("init", Presence::kRequired);
  if (!t) {
    return false;
  }
  bool ok = t->readDouble("v_range", p.init_v_range, Presence::kRequired, NumberCheck::nonNegative());
  ok = t->readDouble("w_range", p.init_w_range, Presence::kRequired, NumberCheck::nonNegative()) && ok;
  // TOML integers are signed 64-bit, so seeds ≥ 2^63 cannot be written; [0, 2^63 − 1] is the range.
  std::int64_t seed = 0;
  if (t->readInt("seed", seed, Presence::kRequired, 0, std::numeric_limits<std::int64_t>::max())) {
    p.seed = static_cast<std::uint64_t>(seed);
  } else {
    ok = false;
  }
  t->finish();
  return ok;
}

}  // namespace

void readControllerConfig(TomlReader& reader, core::NnControllerParams& out) {
  core::NnControllerParams& p = out;
  const bool mode_ok = reader.readEnum("mode", p.mode, Presence::kRequired, kModeNames);

  int hidden = core::kNnHidden;
  if (reader.readInt("hidden_units", hidden, Presence::kOptional, 1, kMaxHiddenUnitsInFile) &&
      hidden != core::kNnHidden) {
    reader.error("hidden_units", "must equal the compile-time hidden-layer size kNnHidden = " +
                                     std::to_string(core::kNnHidden) + ", got " + std::to_string(hidden) +
                                     " (N_h is fixed at build time: core/nn/NnParams.hpp)" +
                                     reader.lineOf("hidden_units"));
  }
  reader.readDouble("dt_s", p.dt_s, Presence::kOptional, NumberCheck::leftOpen(0.0, kMaxControllerStep_s));

  readGains(reader, p);
  readTuning(reader, p);
  readRobust(reader, p);
  readInputScale(reader, p);
  const bool init_ok = readInit(reader, p);
  if (mode_ok && init_ok && p.mode == core::ControllerMode::kNn && p.init_v_range == 0.0 &&
      p.init_w_range == 0.0) {
    reader.error("init",
                 "v_range and w_range are both 0: with zero V̂ and Ŵ every hidden unit gets the same "
                 "update and they stay identical forever (SPEC §2.1); randomise at least one" +
                     reader.lineOf("init"));
  }
  reader.finish();
}

Loaded<core::NnControllerParams> loadController(const std::string& path) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<core::NnControllerParams>::failure(std::move(errors));
  }
  core::NnControllerParams params{};
  TomlReader root(*doc, path, "", errors);
  readControllerConfig(root, params);
  return Loaded<core::NnControllerParams>::fromParts(params, std::move(errors));
}

}  // namespace auv::config
