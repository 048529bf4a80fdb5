#pragma once
// Geometric consistency of loop closures: pairwise consistency maximisation (PCM; Mangelson,
// Dominic, Eustice & Vasudevan, ICRA 2018).
//
// Two loop edges k = (a1 -> b1, Z1) and l = (a2 -> b2, Z2) close the cycle
//   C = Z1 * P(b1 -> b2) * Z2^-1 * P(a2 -> a1)
// with the odometry (the non-loop edges) P between their endpoints; C is the identity if both
// measurements are right. The cycle error c = (t_C, log R_C) gets the covariance of the four
// measurements propagated to first order (right perturbations, adjoints); the pair is consistent
// if c^T Sigma_C^-1 c is below a chi2 bound (on x, y, z, yaw for Dof::kFour). The loops kept are
// the maximum clique of the consistency graph (exact branch and bound, greedy beyond a budget);
// every other loop is reported with the pair that condemned it.
//
// Why PCM and not a cycle check on the solved graph: a wrong loop bends the solution towards
// itself, so its residual after a (robust) solve understates its error, while PCM compares raw
// measurements only. The two odometry paths are composed independently, so a shared stretch is
// counted twice: the check is conservative (lenient) there, never stricter than the truth.
#include <memory>
#include <string>
#include <vector>

#include "posegraph/pose_graph.hpp"

namespace slam {

/// chi2 bound (99.9 %) with the degrees of freedom a solve in `dof` sees (4 or 6).
double chi2_bound_999(PoseGraphOptions::Dof dof);

struct LoopConsistencyOptions {
  bool enabled = true;
  PoseGraphOptions::Dof dof = PoseGraphOptions::Dof::kFour;  ///< components compared
  double max_cycle_chi2 = 0;        ///< [-] pairwise bound; 0 = chi2_bound_999(dof)
  long max_search_nodes = 2000000;  ///< exact clique search budget, then the best found so far
  int num_threads = 1;  ///< pair values computed in parallel; the answer does not depend on it
};

struct LoopVerdict {
  int edge = -1;                ///< index into PoseGraph::edges
  bool kept = true;             ///< in the maximum consistent set
  int checked = 0;              ///< loops it could be compared with (odometry-connected)
  int consistent = 0;           ///< ... of which consistent with it
  int conflicts_in_clique = 0;  ///< kept loops it is inconsistent with
  double worst_chi2 = 0;        ///< largest cycle chi2 against a kept loop
  int worst_with = -1;          ///< edge index of that loop
  std::string reason;           ///< for rejected loops
};

struct LoopConsistencyResult {
  std::vector<LoopVerdict> loops;  ///< one per enabled loop edge, in edge order
  std::vector<int> rejected;       ///< edge indices not in the maximum clique
  int clique_size = 0;
  bool exact = true;  ///< false if the search budget ran out (clique maximal, maybe not maximum)
  long search_nodes = 0;
};

/// Cycle chi2 of two loop edges (indices into graph.edges) through the odometry; -1 if their
/// endpoints are not connected by odometry edges.
double loop_pair_chi2(const PoseGraph& graph, int edge_k, int edge_l, PoseGraphOptions::Dof dof);

/// The pairwise cycle chi2 values of one graph's loops, kept between checks of a graph that
/// grows (the pipeline checks once per new submap: without it every check recomputes all
/// pairs, each through the odometry between them, O(loops^2 x nodes) per check). A pair's
/// chi2 depends only on its two measurements, the odometry and the DOF compared; each entry
/// is checked against the edges' content, so an edge replaced at the same index (refinement
/// passes) or changed odometry recomputes. The answers are those of a check without it.
class LoopConsistencyCache {
 public:
  LoopConsistencyCache();
  ~LoopConsistencyCache();
  LoopConsistencyCache(LoopConsistencyCache&&) noexcept;
  LoopConsistencyCache& operator=(LoopConsistencyCache&&) noexcept;
  std::size_t computed() const;  ///< pair chi2 values computed so far (not found in the cache)
  struct State;

 private:
  friend LoopConsistencyResult check_loop_consistency(const PoseGraph&,
                                                      const LoopConsistencyOptions&,
                                                      LoopConsistencyCache*);
  std::unique_ptr<State> state_;
};

/// Checks all enabled loop edges (is_loop) of `graph`; does not modify it. `cache`
/// (optional) keeps pair values between calls on the same growing graph.
LoopConsistencyResult check_loop_consistency(const PoseGraph& graph,
                                             const LoopConsistencyOptions& options,
                                             LoopConsistencyCache* cache = nullptr);

}  // namespace slam
