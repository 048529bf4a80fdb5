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
  /// Inflate the optimised graph's odometry (x, y; yaw) and loop-closure (x, y, yaw)
  /// covariances by their a-posteriori variance factors where the solution's residuals show
  /// them too small (factor > 1; posegraph/variance_factors), before the marginals.
  bool variance_factors = true;
  /// (Off: measured too narrow, docs/results.md.) The odometry edges of dead reckoning's
  /// pose covariances follow the error model of
  /// point_noise (scale xy_per_m as a survey-wide DVL scale error, xy_per_sqrt_m,
  /// yaw_per_sqrt_m, yaw_sigma) and the compass deviation below, instead of the solver's
  /// odometry sigmas (a bound, pessimistic on purpose). posegraph/marginals.hpp.
  bool odometry_from_point_noise = false;
  /// [deg] heading-dependent compass deviation a cos(yaw) + b sin(yaw): sigma of a and of b.
  /// The default is the simulator's AUV (0.25 and 0.15 deg).
  double compass_deviation_sigma = 0.2;
  double water_level_sigma = 0.0;  ///< [m] tide / vertical datum, common to the survey
  double grid_outlier_gate =
      3.0;  ///< [sigma] grid: soundings farther from the cell median are outliers
  bool write_soundings = true;  ///< soundings.csv (x, y, z, thu, tvu per sounding)
  bool write_bag = true;        ///< dem.bag (BAG 2 via GDAL; georeferenced surveys only)
  /// EPSG code of dem.bag's vertical reference. bathyslam reduces no tide: its depths are below
  /// the water surface at each ping (vendor files: the water line; nav depth: below the
  /// surface), so the default is 5829, Instantaneous Water Level height. Give the code of the
  /// datum the input was reduced to, or 0 for "unknown".
  int vertical_datum_epsg = 5829;
};

/// Throws ConfigError naming the key (prefix "uncertainty.") on a bad value.
void validate(const UncertaintyConfig& config);

}  // namespace slam
