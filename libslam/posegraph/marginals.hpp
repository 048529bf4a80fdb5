#pragma once
// Marginal covariances of the optimised node poses: the inverse of the Gauss-Newton
// information J^T J of the pose-graph problem at its solution (robust losses applied, so a
// down-weighted loop counts as little as it did in the solve), block by block, by Ceres'
// sparse covariance estimation (SuiteSparse QR) — no dense inverse of the whole graph.
//
// Gauge: the problem is the solver's, with the same nodes held fixed (the fixed nodes, else
// the first one). Every covariance is therefore relative to the fixed node: it has zero
// covariance, and the others grow with their distance from it through the graph.
//
// Perturbation: left, in the world frame, T = Exp(delta) * T_hat (Ceres' quaternion tangent
// rescaled to the rotation vector) with delta = (x, y, z, rx,
// ry, rz): a world point p = T * p_node moves by dt + drot x (p - t). For a 4-DOF graph
// only x, y, z and rz are estimated; the roll and pitch rows and columns are zero.
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "posegraph/pose_graph.hpp"

namespace slam {

struct PoseMarginals {
  bool valid = false;  ///< false: the information was rank deficient (see message)
  std::string message;
  std::vector<Matrix6d> covariance;  ///< one per graph node, over delta above [m^2, rad^2]
  std::vector<bool> estimated;       ///< false for the fixed nodes and nodes without edges
  double time_s = 0;
};

/// Covariances of the graph's poses as they are now (call after optimize_pose_graph), for
/// the enabled edges, with the objective, loss and DOF of `options`. With
/// `vertical_prior_sigma` > 0 every node also gets an absolute prior on its z at its current
/// value: the vertical reference the odometry factors do not know of (an AUV's pressure
/// depth, a ship's water level), which bounds z instead of letting it walk along the chain.
PoseMarginals pose_marginals(const PoseGraph& graph, const PoseGraphOptions& options,
                             double vertical_prior_sigma = 0);

}  // namespace slam
