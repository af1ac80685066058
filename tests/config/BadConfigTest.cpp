// BadConfigTest.cpp — every kind of bad configuration is refused with an error that names the file, the full
// key and the reason, and no value is returned (docs/architecture.md §6: every error names file, key and
// reason, and nothing starts). Each case is one visible edit of a shipped config written to a temp file, or a
// fixture in tests/data/config/.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ConfigTestSupport.hpp"
#include "config/ControllerConfig.hpp"
#include "config/ThrusterConfig.hpp"
#include "config/TrajectoryConfig.hpp"

namespace auv::config {
namespace {

using test::configPath;
using test::dataPath;
using test::describe;
using test::hasError;

enum class Loader { kController, kThrusters, kTrajectory };

struct BadCase {
  const char* name;  //!< test name suffix
  Loader loader;
  const char* source;  //!< shipped config (relative to config/) to mutate, fixture (relative to
                       //!< data/config/), or nullptr: the whole file is `to`
  bool fixture;        //!< source is a fixture used as is
  const char* from;    //!< text to replace (unused for fixtures)
  const char* to;
  const char* key;     //!< expected ConfigError::key
  const char* reason;  //!< expected substring of ConfigError::reason
};

constexpr const char* kPaper = "controller/npsauv_paper.toml";
constexpr const char* kRov = "vehicles/bluerov2_heavy_thrusters.toml";
constexpr const char* kNps = "vehicles/npsauv_thrusters.toml";
constexpr const char* kSquare = "trajectories/npsauv_paper_square.toml";
constexpr const char* kBox = "trajectories/waypoints_box.toml";

// clang-format off
const BadCase kCases[] = {
  // --- controller -------------------------------------------------------------------------------------
  {"MissingKey", Loader::kController, kPaper, false,
   "lambda = [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]", "", "gains.lambda", "missing required key in [gains]"},
  {"MissingTable", Loader::kController, kPaper, false, "[tuning]\n", "[tunings]\n", "tuning", "missing required key"},
  {"WrongType", Loader::kController, kPaper, false,
   "kappa = 0.0005", "kappa = \"0.0005\"", "tuning.kappa", "expected a number, got a string"},
  {"WrongArraySize", Loader::kController, kPaper, false,
   "kv = [220.0, 220.0, 220.0, 220.0, 220.0, 220.0]", "kv = [220.0, 220.0, 220.0, 220.0, 220.0]",
   "gains.kv", "expected an array of 6 numbers, got 5 elements"},
  {"NegativeGain", Loader::kController, kPaper, false,
   "kv = [220.0, 220.0, 220.0,", "kv = [220.0, 220.0, -220.0,", "gains.kv[2]", "must be > 0, got -220"},
  {"ZeroLambda", Loader::kController, kPaper, false,
   "lambda = [5.0,", "lambda = [0.0,", "gains.lambda[0]", "must be > 0, got 0"},
  {"NegativeKappa", Loader::kController, kPaper, false,
   "kappa = 0.0005", "kappa = -0.0005", "tuning.kappa", "must be >= 0, got -0.0005"},
  {"NanGain", Loader::kController, kPaper, false,
   "f_gain = 545.0", "f_gain = nan", "tuning.f_gain", "must be finite, got nan"},
  {"InfGain", Loader::kController, kPaper, false,
   "kz = 0.01", "kz = inf", "robust.kz", "must be finite, got inf"},
  {"NegativeInputScale", Loader::kController, kPaper, false,
   "eta_d      = [0.1,", "eta_d      = [-0.1,", "input_scale.eta_d[0]", "must be >= 0"},
  {"UnknownKeyTypo", Loader::kController, kPaper, false,
   "lambda = [", "lamda = [", "gains.lamda", "unknown key (expected one of: kv, lambda"},
  {"ZeroInertiaScale", Loader::kController, kPaper, false,
   "lambda = [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]",
   "lambda = [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]\ninertia_scale = [1.0, 1.0, 0.0, 1.0, 1.0, 1.0]",
   "gains.inertia_scale[2]", "must be > 0, got 0"},
  {"UnknownTopLevelKey", Loader::kController, kPaper, false,
   "mode = \"nn\"", "mode = \"nn\"\nhiden_units = 60", "hiden_units", "unknown key"},
  {"UnknownEnum", Loader::kController, kPaper, false,
   "mode = \"nn\"", "mode = \"neural\"", "mode", "unknown value \"neural\" (expected one of \"nn\", \"pd\")"},
  {"HiddenUnitsMismatch", Loader::kController, kPaper, false,
   "hidden_units = 60", "hidden_units = 100", "hidden_units", "kNnHidden = 60, got 100"},
  {"SeedNotInteger", Loader::kController, kPaper, false,
   "seed = 1 ", "seed = 1.5 ", "init.seed", "expected an integer"},
  {"SymmetricInit", Loader::kController, kPaper, false,
   "v_range = 0.5", "v_range = 0.0", "init", "identical forever"},
  {"DtOutOfRange", Loader::kController, kPaper, false,
   "mode = \"nn\"", "mode = \"nn\"\ndt_s = 0.5", "dt_s", "must be in (0, 0.1], got 0.5"},
  {"MalformedToml", Loader::kController, "malformed.toml", true, "", "", "", "TOML syntax error at line 9"},
  // --- thrusters ---------------------------------------------------------------------------------------
  {"NonUnitDirection", Loader::kThrusters, kRov, false,
   "direction = [0.7071067811865476, 0.7071067811865476, 0.0]", "direction = [0.707, 0.707, 0.0]",
   "thruster[1].direction", "must be a unit vector (|d| = 1 within 1e-06), got |d| = 0.999848"},
  {"DirectionWrongSize", Loader::kThrusters, kRov, false,
   "direction = [0.0, 0.0, -1.0]", "direction = [0.0, -1.0]", "thruster[4].direction",
   "expected an array of 3 numbers, got 2 elements"},
  {"RankDeficientParallel", Loader::kThrusters, "thrusters_all_parallel.toml", true, "", "",
   "thruster", "effectiveness matrix has rank 3 < 6"},
  {"RankDeficientTooFew", Loader::kThrusters, nullptr, false, "",
   "[[thruster]]\nname = \"only\"\nposition_m = [0.0, 0.0, 0.0]\ndirection = [1.0, 0.0, 0.0]\n"
   "direction_sign = -1\nmax_forward_thrust_n = 10.0\nmax_reverse_thrust_n = 8.0\ndeadband_command = 0.0\n"
   "rate_limit_n_per_s = 0.0\ncurve = \"quadratic\"\n",
   "thruster", "effectiveness matrix has rank 1 < 6 with 1 thruster:"},
  {"TooManyThrusters", Loader::kThrusters, "thrusters_nine.toml", true, "", "",
   "thruster", "expected 1 to 8 entries, got 9"},
  {"NoThrusters", Loader::kThrusters, nullptr, false, "", "[allocation]\ndt_s = 0.001\n", "thruster",
   "missing required key"},
  {"UnknownCurve", Loader::kThrusters, kRov, false,
   "curve = \"t200\"\n", "curve = \"t100\"\n", "thruster[0].curve", "unknown value \"t100\""},
  {"BadDirectionSign", Loader::kThrusters, kRov, false,
   "direction_sign = 1", "direction_sign = 0.5", "thruster[0].direction_sign", "must be +1 or -1, got 0.5"},
  {"DeadbandOne", Loader::kThrusters, kNps, false,
   "deadband_command = 0.02", "deadband_command = 1.0", "thruster[0].deadband_command", "must be in [0, 1), got 1"},
  {"NegativeThrustLimit", Loader::kThrusters, kNps, false,
   "max_reverse_thrust_n = 1440.0", "max_reverse_thrust_n = -1440.0", "thruster[0].max_reverse_thrust_n",
   "must be > 0, got -1440"},
  {"NanPosition", Loader::kThrusters, kNps, false,
   "position_m = [-2.3, -0.40, 0.0]", "position_m = [-2.3, nan, 0.0]", "thruster[0].position_m[1]",
   "must be finite, got nan"},
  {"NegativeRateLimit", Loader::kThrusters, kNps, false,
   "rate_limit_n_per_s = 64800.0", "rate_limit_n_per_s = -1.0", "thruster[0].rate_limit_n_per_s", "must be >= 0"},
  {"DuplicateName", Loader::kThrusters, kRov, false, "name = \"T2\"", "name = \"T1\"", "thruster[1].name",
   "duplicate thruster name \"T1\" (also thruster[0])"},
  {"UnknownThrusterKey", Loader::kThrusters, kRov, false,
   "deadband_command = 0.0 ", "deadband = 0.0 ", "thruster[0].deadband", "unknown key"},
  {"WeightsWrongSize", Loader::kThrusters, kNps, false,
   "weights = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]", "weights = [1.0, 1.0]", "allocation.weights",
   "expected an array of 8 numbers, got 2 elements"},
  {"NegativeCharacteristicLength", Loader::kThrusters, kNps, false, "characteristic_length_m = 0.0",
   "characteristic_length_m = -0.2", "allocation.characteristic_length_m", "must be >= 0, got -0.2"},
  {"ZeroWeight", Loader::kThrusters, kNps, false,
   "weights = [1.0, 1.0,", "weights = [1.0, 0.0,", "allocation.weights[1]", "must be > 0, got 0"},
  // --- trajectories ------------------------------------------------------------------------------------
  {"ZeroPeriod", Loader::kTrajectory, kSquare, false,
   "period_s = [60.0, 80.0, 50.0, 40.0,", "period_s = [60.0, 80.0, 50.0, 0.0,", "square_wave.period_s[3]",
   "must be > 0, got 0"},
  {"ZeroBandwidth", Loader::kTrajectory, kSquare, false,
   "bandwidth_rad_s = [0.5, 0.5,", "bandwidth_rad_s = [0.5, -0.5,", "filter.bandwidth_rad_s[1]", "must be > 0"},
  {"UnknownMode", Loader::kTrajectory, kSquare, false,
   "mode = \"square_wave\"", "mode = \"square\"", "mode", "unknown value \"square\""},
  {"ModeSectionMissing", Loader::kTrajectory, kSquare, false,
   "mode = \"square_wave\"", "mode = \"waypoints\"", "waypoints", "missing required key"},
  {"PitchAtSingularity", Loader::kTrajectory, kSquare, false,
   "0.06981317007977318, 0.17453292519943295]", "1.6, 0.17453292519943295]", "square_wave.amplitude",
   "pitch |offset| + amplitude must stay below pi/2 rad (ZYX Euler singularity); got 1.6 rad"},
  {"ZeroDwell", Loader::kTrajectory, kBox, false, "dwell_s = 30.0", "dwell_s = 0.0", "waypoints.point[0].dwell_s",
   "must be > 0, got 0"},
  {"WaypointWrongSize", Loader::kTrajectory, kBox, false,
   "eta = [4.0, 0.0, 2.0, 0.0, 0.0, 0.0]", "eta = [4.0, 0.0, 2.0]", "waypoints.point[1].eta",
   "expected an array of 6 numbers, got 3 elements"},
  {"LoopNotBool", Loader::kTrajectory, kBox, false, "loop = true", "loop = \"yes\"", "waypoints.loop",
   "expected a boolean"},
};
// clang-format on

std::vector<ConfigError> load(Loader loader, const std::string& path, bool& has_value) {
  switch (loader) {
    case Loader::kController: {
      const Loaded<core::NnControllerParams> l = loadController(path);
      has_value = l.value.has_value();
      return l.errors;
    }
    case Loader::kThrusters: {
      const Loaded<ThrusterConfig> l = loadThrusters(path);
      has_value = l.value.has_value();
      return l.errors;
    }
    case Loader::kTrajectory:
    default: {
      const Loaded<core::ReferenceParams> l = loadTrajectory(path);
      has_value = l.value.has_value();
      return l.errors;
    }
  }
}

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, IsRefusedWithFileKeyAndReason) {
  const BadCase& c = GetParam();
  std::string path;
  if (c.fixture) {
    path = dataPath(c.source);
  } else if (c.source == nullptr) {
    path = test::writeTemp(std::string(c.name) + ".toml", c.to);
  } else {
    const std::string good = test::readText(configPath(c.source));
    ASSERT_FALSE(good.empty()) << c.source;
    path = test::writeTemp(std::string(c.name) + ".toml", test::replaceOnce(good, c.from, c.to));
  }
  bool has_value = true;
  const std::vector<ConfigError> errors = load(c.loader, path, has_value);
  EXPECT_FALSE(has_value) << "a bad file must not produce a (partial) value";
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(hasError(errors, path, c.key, c.reason))
      << "expected " << path << ": " << c.key << ": …" << c.reason << "…\ngot:\n"
      << describe(errors);
  for (const ConfigError& e : errors) {
    const std::string prefix = e.key.empty() ? path + ": " : path + ": " + e.key + ": ";
    EXPECT_EQ(e.message(), prefix + e.reason);
  }
}

INSTANTIATE_TEST_SUITE_P(AllLoaders, BadConfig, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadCase>& p) {
                           return std::string(p.param.name);
                         });

TEST(BadConfigCollect, EveryErrorOfAFileIsReportedNotJustTheFirst) {
  std::string text = test::readText(configPath(kPaper));
  text = test::replaceOnce(text, "f_gain = 545.0", "f_gain = -545.0");
  text = test::replaceOnce(text, "g_gain = 73.0", "g_gain = nan");
  text = test::replaceOnce(text, "kappa = 0.0005", "kapa = 0.0005");
  text = test::replaceOnce(text, "seed = 1 ", "seed = -1 ");
  const std::string path = test::writeTemp("collect.toml", text);
  const Loaded<core::NnControllerParams> l = loadController(path);
  EXPECT_FALSE(l.ok());
  EXPECT_FALSE(l.value.has_value());
  EXPECT_TRUE(hasError(l.errors, path, "tuning.f_gain", "must be > 0")) << describe(l.errors);
  EXPECT_TRUE(hasError(l.errors, path, "tuning.g_gain", "must be finite"));
  EXPECT_TRUE(hasError(l.errors, path, "tuning.kappa", "missing required key"));
  EXPECT_TRUE(hasError(l.errors, path, "tuning.kapa", "unknown key"));
  EXPECT_TRUE(hasError(l.errors, path, "init.seed", "must be in [0, 9223372036854775807], got -1"));
  EXPECT_EQ(l.errors.size(), 5U) << describe(l.errors);
}

TEST(BadConfigCollect, TooManyWaypointsIsRefused) {
  std::string text =
      "mode = \"waypoints\"\n[filter]\nbandwidth_rad_s = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n[waypoints]\n";
  for (int i = 0; i <= core::kMaxWaypoints; ++i) {
    text +=
        "[[waypoints.point]]\neta = [" + std::to_string(i) + ".0, 0.0, 0.0, 0.0, 0.0, 0.0]\ndwell_s = 1.0\n";
  }
  const std::string path = test::writeTemp("too_many_waypoints.toml", text);
  const Loaded<core::ReferenceParams> l = loadTrajectory(path);
  EXPECT_FALSE(l.value.has_value());
  EXPECT_TRUE(hasError(l.errors, path, "waypoints.point",
                       "expected 1 to " + std::to_string(core::kMaxWaypoints) + " entries, got " +
                           std::to_string(core::kMaxWaypoints + 1)))
      << describe(l.errors);
}

TEST(BadConfigCollect, MissingFileIsRefused) {
  const Loaded<ThrusterConfig> l = loadThrusters("/nonexistent/thrusters.toml");
  EXPECT_FALSE(l.ok());
  ASSERT_EQ(l.errors.size(), 1U);
  EXPECT_EQ(l.errors[0].message(),
            "/nonexistent/thrusters.toml: cannot read file (missing or no permission)");
}

}  // namespace
}  // namespace auv::config
