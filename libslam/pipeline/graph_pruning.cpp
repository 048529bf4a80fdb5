#include "pipeline/graph_pruning.hpp"

#include <sstream>

#include "core/progress.hpp"

namespace slam {

double loop_chi2_bound(PoseGraphOptions::Dof dof) { return chi2_bound_999(dof); }

PrunedSolve solve_and_prune(PoseGraph& graph, const PoseGraphOptions& options,
                            const LoopConsistencyOptions& consistency, Progress* progress,
                            LoopConsistencyCache* cache) {
  PrunedSolve out;
  if (consistency.enabled) {
    LoopConsistencyOptions c = consistency;
    c.dof = options.dof;
    out.consistency = check_loop_consistency(graph, c, cache);
    for (const LoopVerdict& v : out.consistency.loops) {
      if (v.kept) continue;
      graph.edges[v.edge].enabled = false;
      out.switched_off.push_back({v.edge, v.worst_chi2, v.reason, Verdict::kPairwiseInconsistent});
    }
  }
  const double bound = loop_chi2_bound(options.dof);
  for (;;) {
    PoseGraph trial = graph;
    out.summary = optimize_pose_graph(trial, options);
    if (progress) progress->advance();
    out.chi2.assign(graph.edges.size(), 0.0);
    int worst = -1;
    double worst_chi2 = bound;
    for (std::size_t e = 0; e < graph.edges.size(); ++e) {
      const PoseGraphEdge& edge = trial.edges[e];
      if (!edge.enabled) continue;
      out.chi2[e] = edge_chi2(trial, edge, options.dof);
      if (edge.is_loop && out.chi2[e] > worst_chi2)
        worst_chi2 = out.chi2[e], worst = static_cast<int>(e);
    }
    if (worst < 0) {
      for (std::size_t i = 0; i < graph.nodes.size(); ++i)
        graph.nodes[i].T_world_node = trial.nodes[i].T_world_node;
      graph.odometry_terms = trial.odometry_terms;
      return out;
    }
    graph.edges[worst].enabled = false;
    std::ostringstream msg;
    msg << "inconsistent with the graph (chi2 " << worst_chi2 << ")";
    out.switched_off.push_back({worst, worst_chi2, msg.str(), Verdict::kGraphInconsistent});
  }
}

}  // namespace slam
