#include "uncertainty/uncertainty_config.hpp"

#include <cmath>
#include <utility>

#include "core/error.hpp"

namespace slam {

void validate(const UncertaintyConfig& c) {
  const std::pair<const char*, double> sigmas[] = {
      {"sound_speed_sigma", c.sound_speed_sigma},
      {"surface_sound_speed_sigma", c.surface_sound_speed_sigma},
      {"heave_sigma", c.heave_sigma},
      {"vertical_reference_sigma", c.vertical_reference_sigma},
      {"water_level_sigma", c.water_level_sigma},
      {"compass_deviation_sigma", c.compass_deviation_sigma}};
  for (const auto& [key, v] : sigmas)
    if (!(v >= 0) || !std::isfinite(v))
      throw ConfigError(std::string("uncertainty.") + key, "must be a finite value >= 0");
  if (!(c.sound_speed >= 1300 && c.sound_speed <= 1700))
    throw ConfigError("uncertainty.sound_speed", "must be 1300 to 1700 m/s");
  if (c.vertical_datum_epsg < 0)
    throw ConfigError("uncertainty.vertical_datum_epsg", "must be an EPSG code, or 0 (unknown)");
  if (!(c.grid_outlier_gate >= 1))
    throw ConfigError("uncertainty.grid_outlier_gate", "must be at least 1");
}

}  // namespace slam
