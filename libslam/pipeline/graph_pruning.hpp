#pragma once
// Pipeline steps 4-5: switch off loop factors that contradict the other loops (pairwise
// consistency, posegraph/loop_consistency.hpp), solve the pose graph, and switch off loop
// factors the solved graph contradicts.
#include <string>
#include <vector>

#include "pipeline/verdict.hpp"
#include "posegraph/loop_consistency.hpp"
#include "posegraph/pose_graph.hpp"

namespace slam {

class Progress;

struct PrunedEdge {
  int edge = -1;       ///< index into PoseGraph::edges
  double chi2 = 0;     ///< its chi2 after the solve that condemned it (or worst cycle chi2)
  std::string reason;  ///< why, for reports ("pairwise inconsistent: ...", "inconsistent with ...")
  Verdict verdict = Verdict::kGraphInconsistent;  ///< or kPairwiseInconsistent
};

struct PrunedSolve {
  PoseGraphSummary summary;              ///< of the last solve
  std::vector<PrunedEdge> switched_off;  ///< in the order they were switched off
  std::vector<double> chi2;              ///< per edge after the last solve (0 if disabled)
  LoopConsistencyResult consistency;     ///< of the pairwise check before the solves
};

/// chi2 bound (99.9 %) of one factor with the DOF the graph is solved in.
double loop_chi2_bound(PoseGraphOptions::Dof dof);

/// If `consistency.enabled`, first switches off the loop edges outside the maximum set of
/// pairwise consistent loops (compared in options.dof). Then solves `graph`; while some
/// enabled loop edge has chi2 above loop_chi2_bound, the worst is switched off and the graph
/// solved again from the same start. The node poses of the final solve are written back.
/// `progress` (optional) counts the solves; `cache` (optional) keeps the pairwise values
/// between calls on the same growing graph (LoopConsistencyCache).
PrunedSolve solve_and_prune(PoseGraph& graph, const PoseGraphOptions& options,
                            const LoopConsistencyOptions& consistency, Progress* progress = nullptr,
                            LoopConsistencyCache* cache = nullptr);

}  // namespace slam
