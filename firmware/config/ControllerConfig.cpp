// ControllerConfig.cpp — TOML → core::NnControllerParams: one parameter table per section (ParamTable.hpp),
// read and validated by readParams; the same tables print the schema (docs/config-schema.md).
#include "config/ControllerConfig.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "config/ParamTable.hpp"
#include "config/TomlFile.hpp"

namespace auv::config {
namespace {

using P = core::NnControllerParams;

constexpr std::array<EnumName<core::ControllerMode>, 2> kModeNames{{
    {"nn", core::ControllerMode::kNn},
    {"pd", core::ControllerMode::kPd},
}};

constexpr int kMaxHiddenUnitsInFile = 1 << 20;  //!< range accepted by the reader before the == check

/// hidden_units: not stored (N_h is a compile-time constant); only a file written for another N_h is refused.
bool readHiddenUnits(TomlReader& r, const Param<P>& row, P& /*p*/) {
  int hidden = core::kNnHidden;
  if (!r.readInt(row.key, hidden, row.presence, static_cast<int>(row.min), static_cast<int>(row.max))) {
    return false;
  }
  if (hidden != core::kNnHidden) {
    r.error(row.key, "must equal the compile-time hidden-layer size kNnHidden = " +
                         std::to_string(core::kNnHidden) + ", got " + std::to_string(hidden) +
                         " (N_h is fixed at build time: core/nn/NnParams.hpp)" + r.lineOf(row.key));
    return false;
  }
  return true;
}

constexpr Param<P> hiddenUnitsRow() {
  Param<P> p = documented<P>("hidden_units", ParamKind::kInteger, Presence::kOptional, "-",
                             "number of hidden units N_h; checked only: must equal the build's kNnHidden",
                             "= kNnHidden", 0, [](const P&) { return std::to_string(core::kNnHidden); });
  p.min = 1;
  p.max = kMaxHiddenUnitsInFile;
  p.read = readHiddenUnits;
  return p;
}

constexpr std::array<Param<P>, 3> kRoot{{
    choice<&P::mode, kModeNames>("mode", Presence::kRequired,
                                 "\"nn\": PD + NN feed-forward + robust term, weights adapted online; "
                                 "\"pd\": the NN off (same Kv, Λ)"),
    hiddenUnitsRow(),
    number<&P::dt_s>("dt_s", Presence::kOptional, NumberCheck::leftOpen(0.0, kMaxControllerStep_s), "s",
                     "forward-Euler step of the tuning laws; through a firmware file it is 1/[loop] rate_hz "
                     "(leave it out; if given it must be equal)"),
}};

constexpr std::array<Param<P>, 3> kGains{{
    numbers<&P::kv>("kv", Presence::kRequired, NumberCheck::positive(),
                    "N s/m (x, y, z), N m s/rad (φ, θ, ψ)",
                    "diag(Kv): PD gain on the filtered error r = ė + Λe"),
    numbers<&P::lambda>("lambda", Presence::kRequired, NumberCheck::positive(), "1/s",
                        "diag(Λ) of r = ė + Λe"),
    numbers<&P::inertia_scale>("inertia_scale", Presence::kOptional, NumberCheck::positive(),
                               "kg (x, y, z), kg m² (φ, θ, ψ)",
                               "per-DOF scale S of τ_η = S·(f̂ + Kv r + robust r); 1 = the paper's equations "
                               "literally (core/nn/NnParams.hpp)"),
}};

constexpr std::array<Param<P>, 4> kTuning{{
    number<&P::f_gain>("f_gain", Presence::kRequired, NumberCheck::positive(), "-",
                       "F = f·I: output-layer adaptation gain"),
    number<&P::g_gain>("g_gain", Presence::kRequired, NumberCheck::positive(), "-",
                       "G = g·I: hidden-layer adaptation gain"),
    number<&P::kappa>("kappa", Presence::kRequired, NumberCheck::nonNegative(), "-", "e-modification gain κ"),
    number<&P::adaptation_hold_shortfall>(
        "adaptation_hold_shortfall", Presence::kOptional, NumberCheck::nonNegative(), "-",
        "anti-windup: no adaptation on a tick after ‖τ_ach − τ‖/‖τ‖ exceeded "
        "this; 0 = off"),
}};

constexpr std::array<Param<P>, 3> kRobust{{
    number<&P::kz>("kz", Presence::kRequired, NumberCheck::nonNegative(), "N s/m per unit ‖Ẑ‖_F",
                   "robustifying gain Kz"),
    number<&P::z_bound>("z_bound", Presence::kRequired, NumberCheck::nonNegative(), "-",
                        "Z_B, assumed bound on the ideal weights' ‖Z‖_F"),
    number<&P::weight_norm_limit>("weight_norm_limit", Presence::kOptional, NumberCheck::nonNegative(), "-",
                                  "‖Ẑ‖_F projection radius; 0 = off"),
}};

/// The five blocks of the NN input x, paper eq. (30), in order; each block is x, y, z, φ, θ, ψ.
constexpr std::array<Param<P>, 5> kInputScale{{
    numbersAt<&P::input_scale, core::kNnBlockEtaDDot, core::kDof>(
        "eta_d_dot", Presence::kOptional, NumberCheck::nonNegative(), "s/m, s/rad", "scale of η̇d"),
    numbersAt<&P::input_scale, core::kNnBlockEtaDDdot, core::kDof>(
        "eta_d_ddot", Presence::kOptional, NumberCheck::nonNegative(), "s²/m, s²/rad", "scale of η̈d"),
    numbersAt<&P::input_scale, core::kNnBlockEtaD, core::kDof>(
        "eta_d", Presence::kOptional, NumberCheck::nonNegative(), "1/m, 1/rad", "scale of ηd"),
    numbersAt<&P::input_scale, core::kNnBlockEtaDot, core::kDof>(
        "eta_dot", Presence::kOptional, NumberCheck::nonNegative(), "s/m, s/rad", "scale of η̇"),
    numbersAt<&P::input_scale, core::kNnBlockEta, core::kDof>(
        "eta", Presence::kOptional, NumberCheck::nonNegative(), "1/m, 1/rad", "scale of η"),
}};

constexpr std::array<Param<P>, 2> kMeasurementFilter{{
    numbers<&P::filter_eta_cutoff_rad_s>("eta_cutoff_rad_s", Presence::kOptional, NumberCheck::nonNegative(),
                                         "rad/s", "low-pass cutoff ω_f per state of η; 0 = off"),
    numbers<&P::filter_nu_cutoff_rad_s>("nu_cutoff_rad_s", Presence::kOptional, NumberCheck::nonNegative(),
                                        "rad/s", "low-pass cutoff ω_f per state of ν; 0 = off"),
}};

// TOML integers are signed 64-bit, so seeds ≥ 2^63 cannot be written; [0, 2^63 − 1] is the range.
constexpr std::array<Param<P>, 3> kInit{{
    number<&P::init_v_range>("v_range", Presence::kRequired, NumberCheck::nonNegative(), "-",
                             "V̂(0) uniform in ±v_range"),
    number<&P::init_w_range>("w_range", Presence::kRequired, NumberCheck::nonNegative(), "-",
                             "Ŵ(0) uniform in ±w_range"),
    integer<&P::seed>("seed", Presence::kRequired, 0, std::numeric_limits<std::int64_t>::max(), "-",
                      "SplitMix64 seed of the weight initialisation"),
}};

struct SectionOf {
  std::string_view name;
  Presence presence;
  std::span<const Param<P>> rows;
  std::string_view doc;
};

constexpr std::array<SectionOf, 6> kSections{{
    {"gains", Presence::kRequired, kGains, ""},
    {"tuning", Presence::kRequired, kTuning, ""},
    {"robust", Presence::kRequired, kRobust, ""},
    {"input_scale", Presence::kOptional, kInputScale,
     "NN input scaling x_i ← s_i·x_i, per block of x (each block in the order x, y, z, φ, θ, ψ); a block "
     "left out keeps its default."},
    {"measurement_filter", Presence::kOptional, kMeasurementFilter,
     "First-order low-pass on the navigation solution before the law (core/MeasurementFilter.hpp), exact "
     "discretisation at the loop period; roll and yaw are filtered across ±π. Costs atan(ω_c/ω_f) of phase "
     "margin at the loop's crossover ω_c (docs/nn-controller.md §12). Left out: off."},
    {"init", Presence::kRequired, kInit,
     "In mode \"nn\", v_range = w_range = 0 is rejected: with zero V̂ and Ŵ every hidden unit gets the same "
     "update and they stay identical forever."},
}};

}  // namespace

void readControllerConfig(TomlReader& reader, core::NnControllerParams& out, const LoopPeriod* loop) {
  P& p = out;
  const bool mode_ok = kRoot[0].read(reader, kRoot[0], p);
  readParams<P>(reader, std::span(kRoot).subspan(1), p);
  applyLoopPeriod(reader, loop, p.dt_s);
  bool init_ok = false;
  for (const SectionOf& s : kSections) {
    if (std::optional<TomlReader> t = reader.table(s.name, s.presence)) {
      const bool ok = readParams(*t, s.rows, p);
      t->finish();
      if (s.name == "init") {
        init_ok = ok;
      }
    }
  }
  if (mode_ok && init_ok && p.mode == core::ControllerMode::kNn && p.init_v_range == 0.0 &&
      p.init_w_range == 0.0) {
    reader.error("init",
                 "v_range and w_range are both 0: with zero V̂ and Ŵ every hidden unit gets the same "
                 "update and they stay identical forever; randomise at least one" +
                     reader.lineOf("init"));
  }
  reader.finish();
}

Loaded<core::NnControllerParams> loadController(const std::string& path, const LoopPeriod* loop) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<core::NnControllerParams>::failure(std::move(errors));
  }
  core::NnControllerParams params{};
  TomlReader root(*doc, path, "", errors);
  readControllerConfig(root, params, loop);
  return Loaded<core::NnControllerParams>::fromParts(params, std::move(errors));
}

void printControllerSchema(std::ostream& out) {
  const P defaults{};
  printSection<P>(out, "Top level", "", kRoot, defaults);
  for (const SectionOf& s : kSections) {
    const std::string title = "`[" + std::string(s.name) + "]`" +
                              (s.presence == Presence::kRequired ? " (required)" : " (optional)");
    printSection<P>(out, title, s.doc, s.rows, defaults);
  }
}

}  // namespace auv::config
