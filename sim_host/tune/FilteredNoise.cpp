// FilteredNoise.cpp — the filtered noise's RMS and tick change (FilteredNoise.hpp, docs/gain-design.md §3).
#include "sim_host/tune/FilteredNoise.hpp"

#include <cmath>

namespace auv::tune {

double filterAlpha(double cutoff_rad_s, double dt_s) {
  return cutoff_rad_s > 0.0 ? -std::expm1(-cutoff_rad_s * dt_s) : 1.0;  // as MeasurementFilter.cpp
}

double filteredRms(double sigma, double alpha, double phi) {
  const double a = 1.0 - alpha;
  // 1 − a² = α(2 − α), written so that α → 0 keeps its digits.
  return sigma * alpha * std::sqrt((1.0 + a * phi) / (alpha * (2.0 - alpha) * (1.0 - a * phi)));
}

double filteredTickChange(double sigma, double alpha, double phi) {
  const double a = 1.0 - alpha;
  return sigma * alpha * std::sqrt(2.0 * (1.0 - phi) / ((2.0 - alpha) * (1.0 - a * phi)));
}

}  // namespace auv::tune
