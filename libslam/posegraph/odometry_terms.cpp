#include "posegraph/odometry_terms.hpp"

#include <ceres/autodiff_cost_function.h>

#include "posegraph/information.hpp"

namespace slam::posegraph_detail {
namespace {

struct TermsPrior {
  explicit TermsPrior(const Eigen::Vector3d& sigma) : sigma(sigma) {}
  template <typename T>
  bool operator()(const T* g, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = g[k] / T(sigma[k]);
    return true;
  }
  Eigen::Vector3d sigma;
};

}  // namespace

Eigen::Matrix<double, 6, 3> odometry_terms_derivative(const PoseGraphEdge& e, double yaw_from,
                                                      double yaw_to) {
  const Eigen::Matrix3d Rt = e.T_from_to.linear().transpose();
  const Eigen::Vector3d t(e.T_from_to.translation().x(), e.T_from_to.translation().y(), 0);
  const Eigen::Vector3d turned = Eigen::Vector3d::UnitZ().cross(t);
  const double dc = std::cos(yaw_to) - std::cos(yaw_from),
               ds = std::sin(yaw_to) - std::sin(yaw_from);
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  B.block<3, 1>(0, 0) = Rt * t;
  B.block<3, 1>(0, 1) = 0.5 * dc * Rt * turned;
  B.block<3, 1>(0, 2) = 0.5 * ds * Rt * turned;
  B(5, 1) = dc;
  B(5, 2) = ds;
  return B;
}

WithOdometryTerms::WithOdometryTerms(ceres::CostFunction* inner, const Eigen::MatrixXd& UB)
    : inner_(inner), UB_(UB) {
  set_num_residuals(inner->num_residuals());
  *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  mutable_parameter_block_sizes()->push_back(3);
}

bool WithOdometryTerms::Evaluate(double const* const* p, double* r, double** J) const {
  if (!inner_->Evaluate(p, r, J)) return false;
  const std::size_t n = inner_->parameter_block_sizes().size();
  const double* g = p[n];
  for (int i = 0; i < num_residuals(); ++i) {
    for (int k = 0; k < 3; ++k) r[i] += UB_(i, k) * g[k];
    if (J && J[n])
      for (int k = 0; k < 3; ++k) J[n][i * 3 + k] = UB_(i, k);
  }
  return true;
}

ceres::CostFunction* odometry_terms_prior(const Eigen::Vector3d& sigma) {
  return new ceres::AutoDiffCostFunction<TermsPrior, 3, 3>(new TermsPrior(sigma));
}

Eigen::MatrixXd whitened_terms_derivative(const PoseGraphEdge& e, const Matrix6d& information,
                                          double yaw_from, double yaw_to, bool six) {
  const Eigen::Matrix<double, 6, 3> B6 = odometry_terms_derivative(e, yaw_from, yaw_to);
  if (six) return information_sqrt_upper(information) * B6;
  const int idx[4] = {0, 1, 2, 5};
  Eigen::Matrix<double, 4, 3> B4;
  for (int r = 0; r < 4; ++r) B4.row(r) = B6.row(idx[r]);
  return information_sqrt_upper(four_dof_information(information)) * B4;
}

}  // namespace slam::posegraph_detail
