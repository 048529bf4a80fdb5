#pragma once
// Survey-wide trajectory refinement at ping resolution ("bathymetric bundle adjustment"):
// after the submap pose graph, the whole navigation is solved again as a trajectory with
// knots every refinement.knot_spacing seconds (refine/trajectory_model.hpp), tied by
// dead-reckoning factors with an estimated error model (DVL speed scale, compass bias with
// a random walk and deviation, DVL velocity-bias random walk, depth offset) and by
// sounding-to-surface residuals between the overlapping swaths the graph accepted: every
// sounding placed by its own ping's pose, point-to-plane against the other swath's local
// surface (a fitted plane, or a triangle of its soundings: refinement.surface_model),
// robust loss, correspondences re-found for a few outer iterations. Optional absolute fixes
// (USBL/LBL/GNSS) make the map absolute. Ceres, sparse Cholesky (SuiteSparse); the
// answer does not depend on the thread count.
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/survey.hpp"
#include "refine/refinement_config.hpp"
#include "submap/point_noise.hpp"
#include "submap/submap.hpp"

namespace slam {

/// Absolute fixes are the survey's (core/survey.hpp, fixes.csv).
using AbsoluteFix = PositionFix;

/// Estimated dead-reckoning error parameters (in the conventions of sim/dead_reckoning.hpp).
struct DeadReckoningEstimate {
  double dvl_scale_error = 0;  ///< [-] DR speed / true speed - 1
  /// [deg] compass bias (added to the true heading), mean over the survey. Without fixes a
  /// constant bias turns the whole map rigidly and is not observable: the first knot keeps
  /// the submap graph's heading (the gauge) and this is the bias relative to it.
  double heading_bias_deg = 0;
  double heading_bias_start_deg = 0, heading_bias_end_deg = 0;  ///< [deg] first and last knot
  double deviation_cos_deg = 0, deviation_sin_deg = 0;          ///< [deg]
  double depth_offset = 0;       ///< [m] reported minus true depth (needs vertical fixes)
  double velocity_bias_rms = 0;  ///< [m/s] RMS of the DVL velocity bias over the knots
};

/// The truth-free acceptance test: the held-out pairs' sounding disagreement at the submap
/// graph's trajectory and at the refined one (refinement.holdout_every).
struct RefinementAcceptance {
  bool tested = false;   ///< held-out pairs with soundings in common were found
  bool accepted = true;  ///< keep the refined trajectory (untested with holdout_every = 0)
  int holdout_pairs = 0;
  std::size_t holdout_soundings = 0;
  /// [m] RMS point-to-plane distance of the held-out soundings, each clamped at
  /// min_correspondence (a sounding that lost its match counts as that far)
  double rms_graph = 0, rms_refined = 0;
  std::string reason;
};

struct RefinementResult {
  bool ran = false;
  RefinementAcceptance acceptance;
  /// The run uses the refined trajectory (ran and accepted); otherwise the graph's.
  bool used() const { return ran && acceptance.accepted; }
  bool converged = false;  ///< last solve converged
  int knots = 0;
  int outer_iterations = 0;
  int solver_iterations = 0;          ///< summed over the outer iterations
  std::size_t surface_residuals = 0;  ///< in the last outer iteration
  int fixes_used = 0,
      fix_outliers = 0;  ///< outliers: |whitened residual| > fix_loss_scale at the end
  /// [m] RMS point-to-plane distance of the last outer iteration's correspondences at the
  /// submap-graph trajectory and at the refined one.
  double surface_rms_before = 0, surface_rms_after = 0;
  double initial_cost = 0, final_cost = 0;
  DeadReckoningEstimate estimate;
  std::vector<NavSample> nav;                              ///< refined, one per input nav sample
  std::vector<std::vector<Eigen::Vector3d>> world_points;  ///< every submap point, per ping
  std::vector<Eigen::Isometry3d> T_world_submap;           ///< refined pose at each anchor ping
  double time_s = 0;
  std::string message;
};

/// Refines the trajectory of `survey` (survey.nav is the dead reckoning the submaps were
/// built with). `overlaps` are (target, source) submap indices of accepted pairs,
/// `nav_init` the submap graph's corrected navigation (one per survey.nav sample).
RefinementResult refine_trajectory(const Survey& survey, const std::vector<Submap>& submaps,
                                   const std::vector<std::pair<int, int>>& overlaps,
                                   const std::vector<NavSample>& nav_init,
                                   const std::vector<AbsoluteFix>& fixes,
                                   const RefinementConfig& config, const PointNoiseConfig& noise,
                                   int threads);

}  // namespace slam
