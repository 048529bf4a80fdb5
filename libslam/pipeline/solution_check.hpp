#pragma once
// Pipeline step 4b: is the optimised navigation better than dead reckoning? Decided
// without the truth, by cross-validation over the loop closures: the loops are dealt into
// folds; for each fold the graph is solved from dead reckoning without that fold's loops,
// and the held-out pairs' map consistency (eval/consistency.hpp in surface mode, the two
// submaps alone) is
// compared with their consistency at dead reckoning. A solution whose held-out pairs do not
// fit clearly better than at dead reckoning (validation.check_min_gain) does not generalise — its
// registrations contradict the seabed — and the run falls back to dead reckoning, says so and
// records the decision. With a single loop, which cannot be held out, the solved pair itself
// (in-sample) must fit better by check_min_gain; validation.check_in_sample also refuses a
// cross-validated solution whose own loop pairs fit worse than at dead reckoning.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "config/pipeline_config.hpp"
#include "posegraph/pose_graph.hpp"
#include "submap/submap.hpp"

namespace slam {

struct SolutionCheck {
  bool ran = false;  ///< false: switched off, or no loop to judge by
  int loops = 0;     ///< enabled loop factors of the solved graph
  int folds = 0;
  int improved_pairs = 0;  ///< held-out pairs that fit better than at dead reckoning
  /// Mean consistency RMS [m] of the held-out loop pairs: at dead reckoning, at the
  /// solutions without their fold, and at the full solution (in-sample).
  double consistency_dr = 0, consistency_held_out = 0, consistency_solved = 0;
  /// The graph had a single loop and validation.single_loop_vertical_only: the loop was held
  /// to dead reckoning in x, y and yaw before the check (hold_single_loop_horizontal).
  bool vertical_only = false;
  bool passed = true;
  std::string decision = "optimized";  ///< optimized | dead reckoning
  std::string reason;
};

/// When `graph` has exactly one enabled loop: its measurement's x, y and yaw are replaced by
/// dead reckoning's relative pose (its z kept, in the loop's frame) and the graph is solved
/// again from dead reckoning, so the loop corrects only the vertical offset between its two
/// submaps. Returns whether it did. Deterministic.
bool hold_single_loop_horizontal(PoseGraph& graph,
                                 const std::vector<Eigen::Isometry3d>& T_world_submap_dr,
                                 const PoseGraphOptions& options);

/// `graph` is solved (its node poses are the candidate solution); T_world_submap_dr are the
/// dead-reckoning poses, `submaps` the clouds. Deterministic; the graph is not changed.
SolutionCheck check_solution(const PoseGraph& graph,
                             const std::vector<Eigen::Isometry3d>& T_world_submap_dr,
                             const std::vector<Submap>& submaps, const PipelineConfig& config);

}  // namespace slam
