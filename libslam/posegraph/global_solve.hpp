#pragma once
// The 6-DOF solve that reaches the global optimum on the standard benchmarks: chordal
// initialisation, then a local solve of either SE-Sync's chordal objective or (`ml`) the
// maximum-likelihood problem with each edge's full information in g2o's error convention.
// On sphere2500, torus3D, parking-garage and smallGrid3D the ml solve from the chordal
// initialisation reaches the chi2 of an ml solve from the chordal optimum (to 1e-9, see
// docs/posegraph.md), so the chordal stage before ml is off by default.
// Used by `bathyslam optimize` and bench/bench_posegraph.
#include <string>

#include "posegraph/chordal_init.hpp"
#include "posegraph/pose_graph.hpp"

namespace slam {

struct GlobalSolveOptions {
  enum class Objective { kMl, kChordal };
  Objective objective = Objective::kMl;
  bool chordal_init = true;    ///< start from the chordal relaxation instead of the given poses
  bool chordal_stage = false;  ///< kMl: solve the chordal objective before the ML problem
  /// Local solver settings; dof and objective are set by the stages (6-DOF throughout).
  PoseGraphOptions solver = [] {
    PoseGraphOptions o;
    o.dof = PoseGraphOptions::Dof::kSix;
    o.loss = PoseGraphOptions::Loss::kNone;
    o.max_iterations = 100;
    // Ceres' default (and the baseline's). 1e-9 cost one more factorisation per solve; the
    // value reached differs by < 5e-7 relative (smallGrid3D ml, the largest on the benchmarks).
    o.function_tolerance = 1e-6;
    o.gradient_tolerance = 1e-12;
    o.parameter_tolerance = 1e-10;
    o.initial_trust_region_radius = 1e8;
    o.nonmonotonic_steps = true;
    return o;
  }();
};

struct GlobalSolveResult {
  ChordalInitResult init;
  PoseGraphSummary chordal_solve, ml_solve;  ///< stages that ran (iterations 0 otherwise)
  double initial_objective = 0;  ///< chosen objective at the given poses (chi2 or SE-Sync f)
  double final_objective = 0;    ///< ... at the result
  double g2o_chi2 = 0;           ///< g2o's chi2 of the result
  double sesync_f = 0;           ///< SE-Sync's objective of the result
  int iterations = 0;            ///< local-solver iterations, all stages
  double time_s = 0;             ///< [s] initialisation and solves
  bool converged = false;        ///< the last stage converged
};

GlobalSolveResult solve_pose_graph_globally(PoseGraph& graph, const GlobalSolveOptions& options);

}  // namespace slam
