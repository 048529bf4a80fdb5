#pragma once
// Covariance of a registration result, honest about weakly constrained directions.
//
// All models are sandwiches cov = H^-1 M H^-1 over the perturbation d' about a pivot c
// (factors.hpp), evaluated in units where rotations are scaled by the lever arm L (the RMS
// distance of the inlier points from c), so that metres and radians compare. Eigen-directions
// of the scaled H below degeneracy_ratio x the largest are degenerate: the data say nothing
// there, so they get degenerate_variance instead of a fake-precise 1/lambda. The result is
// mapped to the left perturbation about the target origin: d = Ad(Tc) d'.
#include <Eigen/Core>
#include <vector>

#include "core/pose.hpp"

namespace slam {

struct CovarianceOptions {
  bool four_dof = false;             ///< only x, y, z, yaw estimated
  double degeneracy_ratio = 1e-3;    ///< relative eigenvalue threshold (scaled H)
  double degenerate_variance = 100;  ///< [m^2] (rotations: / L^2 [rad^2])
  double scale = 1.0;                ///< multiplies the covariance
  /// Spatial blocks per horizontal axis of the overlap for the cluster-robust meat of the
  /// point-to-plane models (correlated residuals, see point_to_plane_covariance); 0 = off.
  int blocks = 0;
  /// Directions held unobserved whatever the data say (perturbation about the pivot, order
  /// x, y, z, rx, ry, rz; unit): they get degenerate_variance and are reported degenerate.
  std::vector<Vector6d> held;
};

struct RegistrationCovariance {
  Matrix6d covariance = Matrix6d::Identity();   ///< about the target origin [m^2, rad^2]
  Matrix6d information = Matrix6d::Zero();      ///< H about the target origin
  std::vector<Vector6d> degenerate_directions;  ///< unit, about the target origin
  double residual_variance = 0;
};

/// One inlier pair at the solution, in the target frame.
struct PlaneObservation {
  Eigen::Vector3d q;       ///< transformed source point [m]
  Eigen::Vector3d normal;  ///< target unit normal at the matched point
  double residual = 0;     ///< n . (q - p_t) [m]
  int target_index = -1;   ///< matched target point (for Censi's shared-noise term)
};

/// Orthonormal columns spanning `held` in the active coordinates `active` (indices into
/// x, y, z, rx, ry, rz) scaled by `scale` (1 for translations, the lever arm for rotations).
Eigen::MatrixXd held_basis(const std::vector<Vector6d>& held, const std::vector<int>& active,
                           const std::vector<double>& scale);
/// Orthonormal basis of the complement of the orthonormal columns `held` in R^n.
Eigen::MatrixXd complement_basis(const Eigen::MatrixXd& held, int n);

/// cov = H^-1 M H^-1 over d' about `pivot` with lever `lever` [m]; H, M given about the pivot.
RegistrationCovariance sandwich_covariance(const Matrix6d& H, const Matrix6d& M,
                                           const Eigen::Vector3d& pivot, double lever,
                                           const CovarianceOptions& options);

/// Point-to-plane model: H = sum J^T J, M = sigma^2 H with sigma^2 = sum r^2 / (n - dof).
/// With `censi`, M is Censi's closed form with the target point noise shared by every
/// source point matched to it (sigma^2 split equally between the two clouds).
/// With options.blocks > 0, M is also measured from the residuals themselves, block by block
/// (cluster-robust sandwich): the overlap is cut into blocks x blocks cells along its
/// horizontal principal axes, each cell's gradient g_k = sum J^T r is one independent
/// sample, M_blocks = K / (K - 1) sum g_k g_k^T over the K occupied cells, and M is the
/// larger of the two in every direction (M_blocks clamped from below by the model's M).
/// Residuals that are correlated across neighbouring soundings (a submap bent by dead
/// reckoning, seabed the voxels alias) then count as one observation per block, not one per
/// correspondence, and a direction in which the parts of the overlap disagree shows it.
RegistrationCovariance point_to_plane_covariance(const std::vector<PlaneObservation>& pairs,
                                                 bool censi, const CovarianceOptions& options);

}  // namespace slam
