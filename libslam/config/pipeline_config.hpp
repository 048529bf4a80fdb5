#pragma once
// Everything `bathyslam run` can be told, as plain structs with defaults and units.
// Read from YAML (config/config_yaml.hpp); docs/configuration.md lists every key.
#include <string>

#include "coarse/coarse_alignment.hpp"
#include "eval/consistency.hpp"
#include "filters/filter_chain.hpp"
#include "filters/spike_filter.hpp"
#include "overlap/footprint.hpp"
#include "posegraph/pose_graph.hpp"
#include "refine/refinement_config.hpp"
#include "registration/registration.hpp"
#include "submap/point_noise.hpp"
#include "submap/submap.hpp"
#include "uncertainty/uncertainty_config.hpp"

namespace slam {

/// Dead-reckoning factor between consecutive submaps; sigmas grow with distance.
struct OdometryConfig {
  double sigma_xy_per_m = 0.01;  ///< [m/m] horizontal sigma per metre travelled
  double sigma_xy_min = 0.05;    ///< [m]
  double sigma_z = 0.1;          ///< [m] pressure depth is absolute and good
  /// [m/h] water-level change between submaps (surface vessels: tide), times the time from
  /// the last ping of one submap to the first of the next, added in quadrature to sigma_z.
  /// 0 for an AUV (pressure depth); a surface survey with passes hours apart needs the
  /// tide's rate (0.3-1 m/h), or the passes' vertical offset fights the odometry.
  double sigma_z_per_hour = 0.0;
  double sigma_yaw_per_sqrt_m = 0.01;  ///< [deg/sqrt(m)]
  double sigma_roll_pitch = 0.05;      ///< [deg] (6-DOF graphs only)
};

/// When a registration is believed, and how much.
struct ValidationConfig {
  double min_inlier_ratio = 0.25;      ///< [-] of the source points (after downsampling)
  double max_rms_distance = 0.8;       ///< [m] RMS distance of inlier pairs after alignment
  double max_translation_jump = 10.0;  ///< [m] change from the initial (predicted) guess
  double max_rotation_jump = 3.0;      ///< [deg]
  double covariance_scale = 1.0;       ///< [-] multiplies every registration covariance
  /// Floors on the factor's sigmas, added in quadrature to the registration's own
  /// covariance. They stand for what a rigid registration cannot see: each submap is
  /// itself bent by the dead-reckoning drift along its track (tens of cm over 250 m).
  double min_sigma_xy = 0.2;    ///< [m] horizontal
  double min_sigma_z = 0.05;    ///< [m]
  double min_sigma_rot = 0.05;  ///< [deg]
  /// Basin test: the pair is registered again from two starts this far from the guess
  /// (diagonals in x, y of the target frame); a registration that does not return to
  /// the same answer (chi2 of the difference under the factor's covariance above
  /// basin_max_chi2) sat in a local minimum and is rejected. 0 = off.
  double basin_offset = 1.0;    ///< [m]
  double basin_max_chi2 = 9.0;  ///< [-]
  /// The basin test's answers as a measured covariance: their spread about the answer
  /// (1/2 sum of e e^T over the two starts, x, y, z, yaw) is added to the registration's
  /// covariance, so that a direction the seabed does not constrain (along a pipeline or
  /// sand-wave crests: the answers stay where they started) gets the variance it shows.
  /// The pair is then refused only when no horizontal direction has a basin (the smaller
  /// horizontal spread eigenvalue above (basin_offset / 2)^2).
  bool basin_covariance = false;
  /// Pairwise consistency of the loop factors before each graph solve (PCM,
  /// posegraph/loop_consistency.hpp): loops outside the largest mutually consistent set are
  /// switched off. Bound on the cycle chi2 of a pair; 0 = the 99.9 % bound of graph.dof.
  bool loop_consistency = true;
  double loop_consistency_chi2 = 0.0;  ///< [-]
  /// Pose vote (pipeline/pose_vote.hpp): when the accepted registrations of a new submap
  /// imply poses further apart than vote_distance or vote_yaw, every pair of the submap is
  /// registered again from each implied pose and the best-confirmed pose wins.
  bool pose_vote = true;
  double vote_distance = 2.0;  ///< [m]
  double vote_yaw = 3.0;       ///< [deg]
  /// Truth-free check of the solution (pipeline/solution_check.hpp): cross-validation over
  /// the loop closures in check_folds folds; a solution whose held-out loop pairs do not fit
  /// the seabed better than at dead reckoning by at least check_min_gain (or whose solved
  /// loop pairs fit worse; with a single loop, the solved pair must itself fit check_min_gain
  /// better) is replaced by dead reckoning.
  bool solution_check = true;
  int check_folds = 5;           ///< [-]
  double check_min_gain = 0.01;  ///< [-] relative
  /// With two folds or more, also refuse a solution whose own (in-sample) loop pairs fit the
  /// seabed worse than at dead reckoning. Off: on fresh random surveys it refused four good
  /// solutions (0.38-0.52 x DR) for in-sample fits 0.7-14 % worse, and caught nothing the
  /// held-out test did not (docs/results.md, generalisation).
  bool check_in_sample = false;
  /// A graph with a single loop cannot be cross-validated, and a registration always fits its
  /// own pair better than dead reckoning did (on flat mud a pair 1.1 m wrong fits 12 % better,
  /// docs/results.md): with this on, such a loop keeps only what a pair of overlapping swaths
  /// shows on any seabed, the vertical offset; x, y and yaw stay at dead reckoning.
  bool single_loop_vertical_only = true;
  /// Testing aid only (posegraph/loop_injection.hpp): after the real registrations, add this
  /// many wrong loop factors per accepted registration (3-8 m, 3-8 deg off, confident).
  double inject_wrong_loops = 0.0;  ///< [-] fraction; 0 = off
  int inject_seed = 1;              ///< [-]
};

struct ExportConfig {
  double dem_cell_size = 1.0;  ///< [m] dem.tif grid
  bool write_map = true;       ///< map.ply (can be large)
};

/// Largest num_threads accepted (docs/configuration.md): more threads than this only add
/// arenas and stacks on any machine bathyslam targets.
constexpr int kMaxThreads = 256;

struct PipelineConfig {
  SubmapConfig submaps;
  FiltersConfig filters;
  OverlapConfig overlap;
  RegistrationSettings registration;
  CoarseConfig coarse;           ///< coarse alignment before registration (off by default)
  PointNoiseConfig point_noise;  ///< per-point covariances for picp / semi-picp
  ValidationConfig validation;
  OdometryConfig odometry;
  /// The pipeline's solve estimates the survey-wide compass deviation (prior sigma 1 deg for
  /// each of a and b) and DVL scale error (0.5 %) with the poses (posegraph/odometry_terms.hpp);
  /// PoseGraphOptions' own defaults (g2o files) do not.
  PoseGraphOptions graph = [] {
    PoseGraphOptions o;
    o.deviation_prior = 1.0;
    o.scale_prior = 0.005;
    return o;
  }();
  RefinementConfig refinement;  ///< survey-wide trajectory refinement after the graph (refine/)
  ExportConfig output;
  ConsistencyConfig evaluation;
  UncertaintyConfig uncertainty;  ///< THU/TVU per sounding, grid, S-44, dem.bag
  int num_threads = 2;  ///< for every parallel stage, 1..kMaxThreads; answers do not depend on it
  /// After the incremental pass, register every pair again from the solved graph's poses
  /// and re-solve, this many times (large drift: the first predictions were metres off).
  int refine_passes = 0;
};

/// `config` with its num_threads handed to every stage's settings that run in parallel
/// (registration, coarse alignment, the pose graph's CHOLMOD). The one place the count is
/// handed down: run_pipeline and compare_methods call it, so a configuration built in code
/// behaves like one loaded from YAML.
inline PipelineConfig with_threads(PipelineConfig config) {
  config.registration.num_threads = config.num_threads;
  config.coarse.num_threads = config.num_threads;
  config.graph.num_threads = config.num_threads;
  return config;
}

}  // namespace slam
