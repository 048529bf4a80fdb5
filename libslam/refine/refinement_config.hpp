#pragma once
// Settings of the survey-wide trajectory refinement (refine/trajectory_refinement.hpp).
// Plain struct; read from the `refinement:` block (config/config_yaml.cpp), listed in
// docs/configuration.md.
#include "core/enum_names.hpp"

namespace slam {

/// Robust loss of the sounding-to-surface residuals.
enum class RefineLoss { kHuber, kCauchy };
template <>
struct EnumNames<RefineLoss> {
  static const std::vector<std::pair<RefineLoss, const char*>>& list() {
    static const std::vector<std::pair<RefineLoss, const char*>> l = {
        {RefineLoss::kHuber, "huber"}, {RefineLoss::kCauchy, "cauchy"}};
    return l;
  }
};

/// Surface of the other swath a sounding is compared with: a plane fitted to the matched
/// sounding's normal_neighbors, or the triangle of the nearest soundings of two adjacent
/// pings (the swath interpolated).
enum class RefineSurface { kPlane, kTriangle };
template <>
struct EnumNames<RefineSurface> {
  static const std::vector<std::pair<RefineSurface, const char*>>& list() {
    static const std::vector<std::pair<RefineSurface, const char*>> l = {
        {RefineSurface::kPlane, "plane"}, {RefineSurface::kTriangle, "triangle"}};
    return l;
  }
};

struct RefinementConfig {
  bool enabled = false;  ///< run it after the pose graph (off: submap graph result)
  /// [s] time between trajectory knots. Seconds, not metres: every error the model carries
  /// (velocity random walk, heading-bias walk, depth walk) grows with time, and a knot
  /// sequence in time covers transits and station-keeping where the track length is ~0.
  double knot_spacing = 10.0;
  int outer_iterations = 4;   ///< correspondences re-found this many times
  int max_iterations = 25;    ///< [-] Ceres iterations per outer iteration
  int points_per_pair = 400;  ///< soundings per direction of each accepted pair
  /// [m] a sounding farther than this from the other swath is unused; the gate shrinks
  /// geometrically from max_correspondence (first outer iteration) to min_correspondence
  /// (last): wide enough for the submap graph's residual error, then tight (a wide gate
  /// matches soundings to the wrong side of a slope and biases the scale).
  double max_correspondence = 1.5;
  double min_correspondence = 0.5;
  int normal_neighbors = 30;  ///< [-] neighbours of the surface point for its plane
  RefineSurface surface_model = RefineSurface::kPlane;
  RefineLoss loss = RefineLoss::kCauchy;
  double loss_scale = 3.0;      ///< [sigma] residuals are whitened, so in standard deviations
  double surface_sigma = 0.02;  ///< [m] added in quadrature to the sonar noise (either model)
  // --- dead-reckoning error model (priors of the factors between knots) ---
  double velocity_noise = 0.015;          ///< [m/sqrt(s)] position random walk of white DVL noise
  double velocity_random_walk = 0.00005;  ///< [m/s/sqrt(s)] DVL velocity-bias random walk
  double heading_bias_walk = 0.015;       ///< [deg/sqrt(s)] compass-bias random walk
  double depth_sigma = 0.05;              ///< [m] pressure depth of a knot about the depth offset
  double depth_walk = 0.002;              ///< [m/sqrt(s)] random walk of the depth correction
  double scale_prior = 0.01;              ///< [-] sigma of the DVL speed-scale factor about 1
  double depth_offset_prior = 1.0;        ///< [m] sigma of the depth-sensor offset about 0
  double deviation_prior = 1.0;           ///< [deg] sigma of the compass deviation terms about 0
  double fix_loss_scale = 3.0;            ///< [sigma] Cauchy scale of absolute fixes
  // --- acceptance (truth-free): keep the refined trajectory only if it is not worse ---
  /// [-] every holdout_every-th accepted pair is left out of the refinement; the refined
  /// trajectory is kept only if those pairs' soundings agree at least as well as at the
  /// submap graph's trajectory (docs/configuration.md). 0: no test, always kept (default:
  /// the test is not yet discriminative, docs/results.md); 1 is refused (nothing left).
  int holdout_every = 0;
};

}  // namespace slam
