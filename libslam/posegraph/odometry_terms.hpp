#pragma once
// Survey-wide terms of the dead reckoning, estimated with the poses or carried by the marginal
// covariances: the DVL scale error s and the heading-dependent compass deviation
// eps(psi) = a cos(psi) + b sin(psi) (one heading error per heading, the same all survey).
// Along a straight line both are invisible to the odometry (its relative poses are right),
// but every turn changes the heading error by eps(psi_to) - eps(psi_from): a yaw jump of up to
// 2 |eps| that is the same at every turn of the survey, and that the odometry's white error
// model counts as noise. Without the terms the loops and the odometry share the jump out and
// the map turns by a fraction of it; with them the loops measure a and b. Private to
// libslam/posegraph/*.cpp (includes Ceres).
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>

#include "posegraph/pose_graph.hpp"

namespace slam::posegraph_detail {

/// d e / d (s, a, b) of an odometry edge's error e (x y z rx ry rz, as the solver's residual)
/// at the yaws of its two nodes [rad]: the yaw jump (cos, sin differences) and the turn of the
/// edge's translation by the mean heading change, and the scale along it.
Eigen::Matrix<double, 6, 3> odometry_terms_derivative(const PoseGraphEdge& edge, double yaw_from,
                                                      double yaw_to);

/// An edge cost plus a linear term in the 3-vector g = (s, a, b) shared by the odometry edges:
/// r = inner(...) + UB g, UB the edge's whitened derivative. Takes ownership of `inner`.
class WithOdometryTerms : public ceres::CostFunction {
 public:
  WithOdometryTerms(ceres::CostFunction* inner, const Eigen::MatrixXd& UB);
  bool Evaluate(double const* const* p, double* r, double** J) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  Eigen::MatrixXd UB_;
};

/// Zero-mean prior on g: r = g / sigma (each sigma > 0).
ceres::CostFunction* odometry_terms_prior(const Eigen::Vector3d& sigma);

/// The whitened derivative UB of an odometry edge with information `information` (6 x 6) at the
/// given yaws: 6 x 3 for a 6-DOF solve, the (x, y, z, yaw) rows under the 4-DOF marginal else.
Eigen::MatrixXd whitened_terms_derivative(const PoseGraphEdge& edge, const Matrix6d& information,
                                          double yaw_from, double yaw_to, bool six);

}  // namespace slam::posegraph_detail
