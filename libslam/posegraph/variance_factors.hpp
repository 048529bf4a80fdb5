#pragma once
// A-posteriori variance factors of the pose graph's factor groups (variance component
// estimation, Helmert / Förstner): how much larger or smaller than stated the errors of the
// odometry and of the loop closures really are, judged from the solution's own residuals and
// not from any truth. For a group g of whitened residual rows v_i (robust weights applied),
//   s_g = sum_{i in g} v_i^2 / r_g,   r_g = sum_{i in g} (1 - h_ii),
// with h_ii = j_i^T (J^T J)^-1 j_i the leverage of row i: r_g is the group's share of the
// redundancy (a chain without loops has none). The groups' covariances are rescaled by s_g
// and the graph re-solved until every s_g settles at 1 (Förstner's iteration); the factors are
// the products. Groups: the odometry's horizontal (x, y) rows, its yaw row, and the loop
// closures' horizontal rows (x, y, yaw). The vertical rows (z, and roll, pitch in 6-DOF) are
// decoupled from them for the estimate and keep factor 1: pressure depth is absolute, and the
// marginals add their own vertical reference (posegraph/marginals).
//
// The graph the caller solved is not changed: apply the factors to a copy for its marginal
// covariances (scale_horizontal_covariances), so the navigation stays the solver's.
#include <string>

#include "posegraph/pose_graph.hpp"

namespace slam {

struct VarianceFactors {
  bool estimated = false;  ///< false: too little redundancy, a non-log objective, or too large
  std::string message;
  double odometry_xy = 1, odometry_yaw = 1, loops = 1;  ///< [-] multiply the group's covariance
  /// [-] each group's redundancy at the last iteration (0: the group keeps factor 1)
  double redundancy_odometry_xy = 0, redundancy_odometry_yaw = 0, redundancy_loops = 0;
  int iterations = 0;
};

struct VarianceFactorOptions {
  /// [-] a group whose redundancy is below this keeps factor 1 (no evidence about it)
  double min_redundancy = 2.0;
  int max_iterations = 8;
  double tolerance = 0.02;    ///< [-] stop when every step's ratio is within 1 +- this
  int max_parameters = 3000;  ///< dense leverages: larger graphs get no estimate (factors 1)
  /// Report factors below 1 as 1: only inflate. The residuals show white errors only; the
  /// coherent ones (a DVL scale, a compass deviation) hide in the solution, so a group that
  /// looks better than stated may not be (measured: deflating halved the THU coverage).
  bool inflate_only = true;
};

/// Estimates the factors of `graph`'s enabled edges at its current poses (the solution),
/// with the objective, loss and DOF of `options` (only Objective::kLog is supported).
VarianceFactors estimate_variance_factors(const PoseGraph& graph, const PoseGraphOptions& options,
                                          const VarianceFactorOptions& vce = {});

/// `graph` with each enabled edge's horizontal covariance (x, y, yaw components; the
/// odometry's x, y and yaw separately) multiplied by its group's factor; vertical untouched.
PoseGraph scale_horizontal_covariances(const PoseGraph& graph, const VarianceFactors& factors);

}  // namespace slam
