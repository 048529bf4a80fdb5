#pragma once
// Dead-reckoning model (DVL + compass/INS): the true velocity is rotated by a
// heading bias that drifts as a random walk, scaled by a speed-scale error and
// perturbed by white velocity noise, then integrated. Depth comes from a pressure
// sensor (white noise, no drift). Drift therefore grows with distance travelled.
// A heading-dependent bias models compass deviation (magnetic compass) or the
// speed error of a gyrocompass: constant along a line, opposite on reciprocal lines.
// A DVL velocity bias can wander as a random walk (velocity_random_walk).
#include <cstdint>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct DeadReckoningConfig {
  double heading_bias = 0.1;         ///< [deg] initial compass bias
  double heading_bias_walk = 0.015;  ///< [deg/sqrt(s)] random walk of the bias
  double speed_scale_error = 0.001;  ///< [-] DVL scale factor error (0.001 = 0.1 %)
  double velocity_noise = 0.03;      ///< [m/s] white noise per axis per nav sample
  double depth_noise = 0.02;         ///< [m] pressure-depth noise
  double heading_noise = 0.01;       ///< [deg] white noise on the reported heading
  double deviation_cos = 0.25;       ///< [deg] heading bias term proportional to cos(heading)
  double deviation_sin = 0.15;       ///< [deg] heading bias term proportional to sin(heading)
  /// A DVL velocity bias (forward, starboard) that wanders as a random walk from zero:
  /// position error then grows like t^1.5. 0 = off (the default scenes have none).
  double velocity_random_walk = 0;  ///< [m/s/sqrt(s)]
};

/// DR navigation sampled at the same times as `truth`; starts at the true pose.
std::vector<NavSample> dead_reckon(const std::vector<NavSample>& truth,
                                   const DeadReckoningConfig& config, std::uint64_t seed);

}  // namespace slam
