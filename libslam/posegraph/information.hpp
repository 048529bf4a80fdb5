#pragma once
// Information-matrix conventions and reductions shared by the solver, g2o I/O and tests.
//
// Ours is over e = (t, log R) (pose_graph.hpp); g2o's is over (t, vec(q)). Near zero error
// vec(q) = log(R) / 2, so with D = diag(1, 1, 1, 1/2, 1/2, 1/2):
//   information_ours = D * information_g2o * D.
// The factors are powers of two, so converting back and forth is exact.
#include <Eigen/Core>

#include "core/pose.hpp"

namespace slam {

Matrix6d information_from_g2o(const Matrix6d& information_g2o);
Matrix6d information_to_g2o(const Matrix6d& information_ours);

/// True if symmetric (relative 1e-9) and positive definite.
bool is_valid_information(const Matrix6d& information);

/// The information with its translation-rotation cross terms (blocks (0..2, 3..5) and
/// (3..5, 0..2)) set to zero.
Matrix6d block_diagonal_information(const Matrix6d& information);

/// Upper square-root factor U = L^T of information = L L^T, so |U e|^2 = e^T information e.
Matrix6d information_sqrt_upper(const Matrix6d& information);
Eigen::Matrix4d information_sqrt_upper(const Eigen::Matrix4d& information);

/// Information of the (x, y, z, yaw) marginal, components 0, 1, 2, 5 of e: invert, take the
/// 4x4 covariance block, invert back.
Eigen::Matrix4d four_dof_information(const Matrix6d& information);

}  // namespace slam
