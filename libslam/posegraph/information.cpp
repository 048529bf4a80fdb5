#include "posegraph/information.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace slam {
namespace {
Vector6d d_ours_from_g2o() {
  Vector6d d;
  d << 1, 1, 1, 0.5, 0.5, 0.5;
  return d;
}
}  // namespace

Matrix6d information_from_g2o(const Matrix6d& information_g2o) {
  const Vector6d d = d_ours_from_g2o();
  return d.asDiagonal() * information_g2o * d.asDiagonal();
}

Matrix6d information_to_g2o(const Matrix6d& information_ours) {
  const Vector6d d_inv = d_ours_from_g2o().cwiseInverse();
  return d_inv.asDiagonal() * information_ours * d_inv.asDiagonal();
}

bool is_valid_information(const Matrix6d& information) {
  if (!information.allFinite()) return false;
  const double scale = information.cwiseAbs().maxCoeff();
  if (!(scale > 0)) return false;
  if ((information - information.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  Eigen::LLT<Matrix6d> llt(information);
  return llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0;
}

Matrix6d block_diagonal_information(const Matrix6d& information) {
  Matrix6d B = information;
  B.topRightCorner<3, 3>().setZero();
  B.bottomLeftCorner<3, 3>().setZero();
  return B;
}

template <int N>
static Eigen::Matrix<double, N, N> sqrt_upper(const Eigen::Matrix<double, N, N>& information) {
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(information);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("pose graph: edge information is not positive definite");
  return llt.matrixU();
}

Matrix6d information_sqrt_upper(const Matrix6d& information) { return sqrt_upper<6>(information); }
Eigen::Matrix4d information_sqrt_upper(const Eigen::Matrix4d& information) {
  return sqrt_upper<4>(information);
}

Eigen::Matrix4d four_dof_information(const Matrix6d& information) {
  Eigen::LDLT<Matrix6d> ldlt(information);
  const Matrix6d cov = ldlt.solve(Matrix6d::Identity());
  const int idx[4] = {0, 1, 2, 5};
  Eigen::Matrix4d sub;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) sub(r, c) = cov(idx[r], idx[c]);
  Eigen::Matrix4d info4 = sub.inverse();
  return 0.5 * (info4 + info4.transpose());
}

}  // namespace slam
