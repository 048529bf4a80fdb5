#pragma once
// Pipeline step 3, for one new submap: when its accepted loop registrations disagree on
// where the submap is (a fine registration from a prediction metres off can settle in a
// neighbouring minimum with as many inliers as the right answer), each implied pose is a
// hypothesis. Every candidate pair of the submap is registered again from each hypothesis
// (fine only); the hypothesis that the largest sum of inlier ratios confirms wins, and the
// registrations that do not confirm it are rejected — unless, started from the winner,
// they return to their own first answer: then the relative pose does not depend on the
// start, the disagreement is in where the graph has placed their targets so far, and the
// graph judges it. The right pose is a fixed point of
// all its pairs; a wrong minimum of one pair does not fit the others. A registration
// rejected only for moving too far from its prediction (PairReport::beyond_jump_only)
// also proposes a hypothesis, which must be confirmed by at least two pairs to win: a far
// answer needs a second witness.
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/pair_registration.hpp"

namespace slam {

struct PoseVoteOptions {
  double agree_distance = 2.0;  ///< [m] two implied poses closer than this (and agree_yaw) agree
  double agree_yaw = 3.0;       ///< [deg] rotation angle between them (yaw in a 4-DOF graph)
};

/// One candidate pair of the submap being placed: its report from the first registration,
/// and the world pose of its target node (already in the graph).
struct VotePair {
  PairReport report;
  Eigen::Isometry3d T_world_target = Eigen::Isometry3d::Identity();
};

struct PoseHypothesis {
  Eigen::Isometry3d T_world_source = Eigen::Isometry3d::Identity();
  std::vector<int> proposed_by;   ///< pairs whose first registration implied it
  bool far = false;               ///< proposed only by registrations beyond the jump bounds
  std::vector<int> confirmed_by;  ///< pairs accepted from it that land within agreement
  double score = 0;               ///< sum of the confirming pairs' inlier ratios
};

struct PoseVoteResult {
  /// The accepted registrations disagreed, or a far answer was proposed.
  bool contested = false;
  std::vector<PoseHypothesis> hypotheses;
  int winner = -1;  ///< index into hypotheses; -1 when not contested
  /// Final report per pair (same order as the input): for a contested vote, the pairs
  /// confirming the winner carry their registration from it, the others are rejected.
  std::vector<PairReport> reports;
};

/// Registers pair `index` from a world pose of the source submap (fine stage only).
using RegisterFrom =
    std::function<PairReport(std::size_t index, const Eigen::Isometry3d& T_world_source)>;

/// World pose of the source implied by an accepted report.
Eigen::Isometry3d implied_source_pose(const VotePair& pair);

/// True when two world poses agree within the options' distance and yaw.
bool poses_agree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                 const PoseVoteOptions& options);

/// Decides between the poses the accepted registrations of one submap imply (see above).
/// Deterministic: hypotheses are formed and scored in pair order; ties keep the earlier one.
PoseVoteResult vote_submap_pose(const std::vector<VotePair>& pairs,
                                const RegisterFrom& register_from, const PoseVoteOptions& options);

}  // namespace slam
