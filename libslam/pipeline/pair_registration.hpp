#pragma once
// Pipeline step 3 for one overlapping pair: register the source submap onto the
// target from a predicted relative pose, check the result, and score it against
// the truth when the survey is simulated.
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "coarse/coarse_alignment.hpp"
#include "config/pipeline_config.hpp"
#include "overlap/footprint.hpp"
#include "pipeline/submap_builder.hpp"
#include "pipeline/verdict.hpp"

namespace slam {

class PreparedCloud;

/// One overlapping pair and what became of its registration.
struct PairReport {
  SubmapPair pair;
  RegistrationResult registration;
  Eigen::Isometry3d T_target_source_init = Eigen::Isometry3d::Identity();  ///< the prediction used
  CoarseResult coarse;  ///< coarse alignment (method "none" when off or not needed)
  /// Start of the reported fine registration: the coarse answer if it was used, else the
  /// prediction.
  Eigen::Isometry3d T_target_source_start = Eigen::Isometry3d::Identity();
  bool accepted = false;  ///< outcome == Verdict::kAccepted
  Verdict outcome = Verdict::kNotRegistered;
  std::string verdict;  ///< "accepted" or why it was rejected (human text)
  /// Rejected only because it moved further from its start than max_translation_jump /
  /// max_rotation_jump allow (every other check, the basin test included, passed): a far
  /// answer that the pose vote may weigh against the submap's other pairs.
  bool beyond_jump_only = false;
  double chi2_after = 0;                ///< Mahalanobis residual of its factor after optimisation
  double truth_translation_error = -1;  ///< [m] vs true relative pose (simulated), -1 unknown
  double truth_rotation_error = -1;     ///< [deg]
  /// NEES of the factor covariance (factor_covariance) against the true relative pose, over
  /// the graph's DOF (simulated surveys); -1 unknown. Its mean over accepted pairs should be
  /// about the DOF: larger means the graph is handed over-confident factors.
  double truth_nees = -1;
};

/// Each submap's cloud prepared for registration (registration/prepared_cloud.hpp), on first
/// use, and kept for the submap's later registrations; prepared again if a registration asks
/// for another voxel_size. At most `capacity` are kept: the least recently used is dropped
/// and prepared again when needed (the answers do not change, only memory and time; a
/// full-scale pockmarks submap holds about 23 MB prepared). Not thread-safe (nor are the
/// prepared clouds).
class PreparedSubmaps {
 public:
  explicit PreparedSubmaps(const SubmapSet& set, std::size_t capacity = 4);
  ~PreparedSubmaps();
  /// Valid until `capacity` other submaps have been asked for.
  PreparedCloud& get(int submap, double voxel_size);
  std::size_t prepared() const { return prepared_; }  ///< preparations so far

 private:
  const SubmapSet& set_;
  std::size_t capacity_;
  std::vector<std::unique_ptr<PreparedCloud>> clouds_;
  std::vector<int> recent_;  ///< submaps held, most recently used last
  std::size_t prepared_ = 0;
};

/// Registers pair.source onto pair.target from T_target_source_init and applies
/// check_registration and check_basin about the start; only if that fails and a coarse
/// method is configured, coarse-aligns and registers again from the coarse answer.
/// `source_overlap`: fraction of the source footprint shared with the target.
/// accepted/verdict are set; chi2_after is not.
PairReport register_pair(const SubmapSet& set, PreparedSubmaps& prepared, const SubmapPair& pair,
                         const Eigen::Isometry3d& T_target_source_init, double source_overlap,
                         const PipelineConfig& config);

/// True relative pose error of `T_target_source` for pair (target, source), when
/// set.truth_submaps is filled: {translation [m], rotation [deg]}; {-1, -1} otherwise.
std::pair<double, double> truth_error(const SubmapSet& set, int target, int source,
                                      const Eigen::Isometry3d& T_target_source);

}  // namespace slam
