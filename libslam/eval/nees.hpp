#pragma once
// Normalised estimation error squared of a relative pose against the truth: how well a
// covariance describes the error it claims (its expectation is the number of DOF).
#include <Eigen/Geometry>

#include "core/pose.hpp"

namespace slam {

/// e^T C^-1 e for the left-perturbation error e with T_est = exp(e) * T_true (the
/// registration covariance's convention), over x, y, z, yaw (four_dof) or all six
/// components. -1 when the covariance is not positive definite over them.
double relative_pose_nees(const Eigen::Isometry3d& T_true, const Eigen::Isometry3d& T_est,
                          const Matrix6d& covariance, bool four_dof);

}  // namespace slam
