// ScenarioNoise.cpp — the [noise] table of a scenario file for the gain design (ScenarioNoise.hpp).
#include "sim_host/tune/ScenarioNoise.hpp"

#include <optional>

#include "config/NumberCheck.hpp"
#include "config/TomlFile.hpp"
#include "config/TomlReader.hpp"

namespace auv::tune {

void readScenarioNoise(const std::string& path, NavigationNoise& noise,
                       std::vector<config::ConfigError>& errors) {
  using config::NumberCheck;
  using config::Presence;
  std::optional<toml::table> doc = config::parseTomlFileWithIncludes(path, errors);
  if (!doc) {
    return;
  }
  config::TomlReader root(*doc, path, "", errors);
  std::optional<config::TomlReader> table = root.table("noise", Presence::kRequired);
  if (!table) {
    return;
  }
  (void)table->readVector<6>("eta_sigma", noise.eta_sigma, Presence::kOptional, NumberCheck::nonNegative());
  (void)table->readVector<6>("nu_sigma", noise.nu_sigma, Presence::kOptional, NumberCheck::nonNegative());
  (void)table->readVector<6>("eta_drift_sigma", noise.eta_drift_sigma, Presence::kOptional,
                             NumberCheck::nonNegative());
  (void)table->readVector<6>("eta_drift_tau_s", noise.eta_drift_tau_s, Presence::kOptional,
                             NumberCheck::positive());
  (void)table->readVector<6>("nu_drift_sigma", noise.nu_drift_sigma, Presence::kOptional,
                             NumberCheck::nonNegative());
  (void)table->readVector<6>("nu_drift_tau_s", noise.nu_drift_tau_s, Presence::kOptional,
                             NumberCheck::positive());
}

}  // namespace auv::tune
