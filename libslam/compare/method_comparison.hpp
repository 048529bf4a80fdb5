#pragma once
// `bathyslam compare`: every overlapping submap pair registered by every method from
// the dead-reckoning guess, scored the way the MBES registration comparison (Torroba,
// Bore & Folkesson 2018, Table I) scores methods — pairwise consistency error, with and
// without each method's worst pair — plus what the paper could not measure: errors
// against the true relative pose, covariance calibration (NEES), success rate, time.
#include <functional>
#include <string>
#include <vector>

#include "config/pipeline_config.hpp"
#include "core/survey.hpp"
#include "overlap/footprint.hpp"

namespace slam {

/// One method on one pair.
struct PairMethodResult {
  SubmapPair pair;
  std::string method;  ///< registration method, or "initial (DR)" / "ground truth"
  bool converged = false;
  bool accepted = false;  ///< passed the pipeline's checks (validation.*)
  std::string verdict;
  double consistency_rms = 0;     ///< [m] consistency error of the two submaps with this result
  double translation_error = -1;  ///< [m] vs the true relative pose; -1 unknown
  double rotation_error = -1;     ///< [deg]
  /// Signed error of the result against the truth, E = T_true^-1 T_result in the target's
  /// frame (0 when the truth is unknown): the sign shows a bias that the norms above hide.
  Eigen::Vector3d error = Eigen::Vector3d::Zero();  ///< [m]
  double error_yaw_deg = 0;                         ///< [deg]
  /// e^T C^-1 e over the estimated DOF (accepted pairs with known truth, else -1): with the
  /// registration's own covariance, and with the factor's (scaled, floored: what the graph uses).
  double nees = -1, nees_factor = -1;
  int iterations = 0;
  double inlier_ratio = 0;
  double time_s = 0;  ///< [s] one registration (the basin test's restarts excluded)
};

/// One row of the table.
struct MethodSummary {
  std::string method;
  int pairs = 0;
  int converged = 0, accepted = 0;
  int correct = 0;                 ///< within ComparisonTruth tolerances of the truth (-1 unknown)
  double consistency_rms_all = 0;  ///< [m] RMS over pairs of the per-pair consistency RMS
  double consistency_rms_without_worst = 0;  ///< [m] the same with this method's worst pair removed
  double median_translation_error = -1, median_rotation_error = -1;  ///< [m], [deg]
  double rms_translation_error = -1;                                 ///< [m]
  double median_time_s = -1;                         ///< [s]; -1 for the DR and truth rows
  double median_nees = -1, median_nees_factor = -1;  ///< over accepted pairs; -1 unknown
  double mean_nees = -1, mean_nees_factor = -1;      ///< over accepted pairs; -1 unknown
  int nees_dof = 0;                                  ///< 4 (x, y, z, yaw) or 6
};

struct ComparisonResult {
  int submaps = 0;
  std::vector<SubmapPair> pairs;
  bool has_truth = false;
  std::vector<PairMethodResult> rows;  ///< pair-major: every method (and DR, truth) per pair
  std::vector<MethodSummary> table;    ///< initial (DR), each method, ground truth (if known)
};

/// A registration counts as correct within these of the true relative pose.
struct ComparisonTruth {
  double max_translation_error = 0.5;  ///< [m]
  double max_rotation_error = 0.5;     ///< [deg]
};

/// The methods named; throws ConfigError (listing the methods of this build) unless every
/// name is an available registration method (and there is one).
std::vector<RegistrationMethod> parse_method_names(const std::vector<std::string>& methods);

/// Runs the comparison. Methods are registration method names (registration_methods());
/// an unknown one is a ConfigError naming it. Every other setting comes from `config`
/// (registration.*, validation.*, submaps.*, overlap.*, evaluation.*).
ComparisonResult compare_methods(const Survey& survey, const PipelineConfig& config,
                                 const std::vector<std::string>& methods,
                                 const std::function<void(const std::string&)>& log = nullptr,
                                 const ComparisonTruth& truth = {});

/// The table in markdown (Table I style) and CSV; every pair and method as CSV.
std::string comparison_markdown(const ComparisonResult& result);
std::string comparison_csv(const ComparisonResult& result);
std::string comparison_pairs_csv(const ComparisonResult& result);

}  // namespace slam
