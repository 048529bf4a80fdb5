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
  /// With the solver's survey-wide odometry terms (PoseGraphOptions::deviation_prior,
  /// scale_prior; not the odometry model's): their covariance over (scale [-], a, b [rad]),
  /// zero for a term held.
  bool odometry_terms = false;
  Eigen::Matrix3d odometry_terms_covariance = Eigen::Matrix3d::Zero();
  double time_s = 0;
};

/// The dead-reckoning error model the odometry edges are given in the covariance problem, in
/// place of the information the solver used (which may be a pessimistic bound): white errors
/// per edge growing with its track d, and two errors common to the whole survey that the
/// solver does not model but that make dead reckoning drift coherently:
///   x, y per axis: xy_per_sqrt_m^2 d + yaw_per_sqrt_m^2 d^3 / 3 (velocity noise; the lateral
///     walk of the heading's random walk); yaw: yaw_per_sqrt_m^2 d + 2 yaw_sigma^2;
///   z, roll, pitch: the edge's own;
///   a DVL scale error s (sigma scale_sigma): the measured displacement is (1 + s) times the
///     true one, horizontally;
///   a heading-dependent compass deviation eps(yaw) = a cos(yaw) + b sin(yaw) (a, b each of
///     sigma deviation_sigma): an edge's measured yaw change is off by eps(yaw_to) -
///     eps(yaw_from) and its displacement turned by half of that.
/// A constant heading bias turns every edge alike and is invisible in relative measurements.
struct OdometryErrorModel {
  double scale_sigma = 0;      ///< [-]
  double deviation_sigma = 0;  ///< [rad] of each of a, b
  double xy_per_sqrt_m = 0;    ///< [m/sqrt(m)]
  double yaw_per_sqrt_m = 0;   ///< [rad/sqrt(m)]
  double yaw_sigma = 0;        ///< [rad] heading noise per node
  /// [m] per node index i: track from node i to node i + 1 (the odometry edge i -> i + 1);
  /// other odometry edges, or when missing, use the horizontal distance of the measurement.
  std::vector<double> track;
};

/// An odometry edge's covariance over e (6 x 6, x y z rx ry rz) under `model` for its track
/// d [m] (z, roll, pitch: the edge's own), and the derivative (6 x 3) of its error over the
/// survey terms (scale, a, b) given the yaws of its nodes [rad].
Matrix6d odometry_model_covariance(const PoseGraphEdge& edge, double d,
                                   const OdometryErrorModel& model);
Eigen::Matrix<double, 6, 3> odometry_model_derivative(const PoseGraphEdge& edge, double yaw_from,
                                                      double yaw_to);
/// The track d of an odometry edge from node index a to b under `model` (header above).
double odometry_model_track(const PoseGraphEdge& edge, int a, int b,
                            const OdometryErrorModel& model);

/// Covariances of the graph's poses as they are now (call after optimize_pose_graph), for
/// the enabled edges, with the objective, loss and DOF of `options`. With
/// `vertical_prior_sigma` > 0 every node also gets an absolute prior on its z at its current
/// value: the vertical reference the odometry factors do not know of (an AUV's pressure
/// depth, a ship's water level), which bounds z instead of letting it walk along the chain.
/// With `odometry` set, the odometry (non-loop) edges follow that model instead of their own
/// information (the solve is not affected: this is the covariance problem only).
PoseMarginals pose_marginals(const PoseGraph& graph, const PoseGraphOptions& options,
                             double vertical_prior_sigma = 0,
                             const OdometryErrorModel* odometry = nullptr);

}  // namespace slam
