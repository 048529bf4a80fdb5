#pragma once
// Inputs of the total propagated uncertainty that the sonar noise model (submap/point_noise:
// range, beam angle, along-track, attitude; dead reckoning within a submap) does not hold:
// the platform, sound speed and heave. docs/uncertainty.md derives how each term enters.
#include <string>
#include <utility>
#include <vector>

#include "core/enum_names.hpp"

namespace slam {

/// What carries the sonar. kAuv: depth from a pressure sensor (point_noise.depth_sigma), no
/// heave. kShip: the transducer rides the surface; heave_sigma is added to every sounding.
enum class Platform { kAuv, kShip };
template <>
struct EnumNames<Platform> {
  static const std::vector<std::pair<Platform, const char*>>& list() {
    static const std::vector<std::pair<Platform, const char*>> l = {{Platform::kAuv, "auv"},
                                                                    {Platform::kShip, "ship"}};
    return l;
  }
};

struct UncertaintyConfig {
  bool enabled = true;                     ///< per-sounding THU/TVU, grid, S-44, dem.bag
  Platform platform = Platform::kAuv;      ///< auv | ship
  double sound_speed = 1500;               ///< [m/s] nominal speed of sound
  double sound_speed_sigma = 0.5;          ///< [m/s] error of the mean profile (scales range)
  double surface_sound_speed_sigma = 0.5;  ///< [m/s] error at the transducer (beam steering)
  double heave_sigma = 0.05;               ///< [m] residual heave per ping (ship only)
  /// [m] absolute error of each submap's vertical reference (AUV: the pressure sensor's
  /// offset; ship: tide and draft), a prior on every node's z for the pose covariances: the
  /// odometry factors alone let z walk along the chain, which pressure depth does not.
  double vertical_reference_sigma = 0.01;
  double water_level_sigma = 0.0;  ///< [m] tide / vertical datum, common to the survey
  double grid_outlier_gate =
      3.0;  ///< [sigma] grid: soundings farther from the cell median are outliers
  bool write_soundings = true;  ///< soundings.csv (x, y, z, thu, tvu per sounding)
  bool write_bag = true;        ///< dem.bag (BAG 2 via GDAL; georeferenced surveys only)
};

/// Throws ConfigError naming the key (prefix "uncertainty.") on a bad value.
void validate(const UncertaintyConfig& config);

}  // namespace slam
