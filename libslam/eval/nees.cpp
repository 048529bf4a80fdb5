#include "eval/nees.hpp"

#include <Eigen/Cholesky>
#include <vector>

namespace slam {

double relative_pose_nees(const Eigen::Isometry3d& T_true, const Eigen::Isometry3d& T_est,
                          const Matrix6d& covariance, bool four_dof) {
  const Eigen::Matrix3d dR = T_est.linear() * T_true.linear().transpose();
  Vector6d d;
  d.head<3>() = T_est.translation() - dR * T_true.translation();
  d.tail<3>() = so3_log(dR);
  const std::vector<int> idx =
      four_dof ? std::vector<int>{0, 1, 2, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
  const int n = static_cast<int>(idx.size());
  Eigen::MatrixXd C(n, n);
  Eigen::VectorXd e(n);
  for (int i = 0; i < n; ++i) {
    e[i] = d[idx[i]];
    for (int j = 0; j < n; ++j) C(i, j) = covariance(idx[i], idx[j]);
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return -1;
  return e.dot(ldlt.solve(e));
}

}  // namespace slam
