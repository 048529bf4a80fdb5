// Analytic Jacobians of the ICP-family factors against central differences of the
// residual under the same perturbation (pivot_update).
#include "registration/factors.hpp"

#include <gtest/gtest.h>

#include <random>

namespace slam {
namespace {

struct Random {
  std::mt19937 rng{42};
  std::uniform_real_distribution<double> u{-1, 1};
  Eigen::Vector3d vec(double scale) { return scale * Eigen::Vector3d(u(rng), u(rng), u(rng)); }
  Eigen::Isometry3d pose() {
    const Eigen::Vector3d t = vec(20), w = vec(0.5);
    return make_pose(t.x(), t.y(), t.z(), w.x(), w.y(), w.z());
  }
};

// Central differences of f(pivot_update(T, h e_k, pivot)) with respect to each of the 6 DOF.
template <int Rows, typename F>
Eigen::Matrix<double, Rows, 6> numeric_jacobian(const Eigen::Isometry3d& T,
                                                const Eigen::Vector3d& pivot, F f) {
  Eigen::Matrix<double, Rows, 6> J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    const auto plus = f(pivot_update(T, d, pivot));
    d[k] = -h;
    const auto minus = f(pivot_update(T, d, pivot));
    J.col(k) = (plus - minus) / (2 * h);
  }
  return J;
}

TEST(Factors, PointToPointJacobianMatchesNumeric) {
  Random r;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = r.pose();
    const Eigen::Vector3d ps = r.vec(30), pt = r.vec(30), pivot = r.vec(10);
    const Matrix36d analytic = PointToPointFactor::jacobian(T, ps, pivot);
    const auto numeric = numeric_jacobian<3>(T, pivot, [&](const Eigen::Isometry3d& X) {
      return PointToPointFactor::residual(X, ps, pt);
    });
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * (1 + analytic.norm())) << analytic << "\n"
                                                                         << numeric;
  }
}

TEST(Factors, PointToPlaneJacobianMatchesNumeric) {
  Random r;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = r.pose();
    const Eigen::Vector3d ps = r.vec(30), pt = r.vec(30), pivot = r.vec(10);
    const Eigen::Vector3d n = r.vec(1).normalized();
    const RowVector6d analytic = PointToPlaneFactor::jacobian(T, ps, n, pivot);
    const auto numeric = numeric_jacobian<1>(T, pivot, [&](const Eigen::Isometry3d& X) {
      return Eigen::Matrix<double, 1, 1>(PointToPlaneFactor::residual(X, ps, pt, n));
    });
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * (1 + analytic.norm()));
  }
}

TEST(Factors, GicpGradientMatchesNumericCostGradientAtFixedWeight) {
  Random r;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = r.pose();
    const Eigen::Vector3d ps = r.vec(30), pt = T * ps + r.vec(0.5), pivot = r.vec(10);
    Eigen::Matrix3d A = Eigen::Matrix3d::Random(), B = Eigen::Matrix3d::Random();
    const Eigen::Matrix3d Cs = A * A.transpose() + 0.01 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d Ct = B * B.transpose() + 0.01 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d W = GicpFactor::weight(T, Cs, Ct);
    EXPECT_TRUE((W * (Ct + T.linear() * Cs * T.linear().transpose())).isIdentity(1e-9));
    const Matrix36d J = GicpFactor::jacobian(T, ps, pivot);
    const Vector6d analytic = J.transpose() * W * GicpFactor::residual(T, ps, pt);
    const auto numeric = numeric_jacobian<1>(T, pivot, [&](const Eigen::Isometry3d& X) {
      const Eigen::Vector3d e = GicpFactor::residual(X, ps, pt);
      return Eigen::Matrix<double, 1, 1>(0.5 * e.dot(W * e));
    });
    EXPECT_LT((analytic.transpose() - numeric).norm(), 1e-5 * (1 + analytic.norm()));
  }
}

TEST(Factors, PivotUpdateIsAboutThePivot) {
  // A pure rotation about the pivot leaves a point at the pivot fixed.
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d pivot(10, -5, 3);
  Vector6d d = Vector6d::Zero();
  d.tail<3>() = Eigen::Vector3d(0.1, -0.2, 0.3);
  EXPECT_TRUE((pivot_update(T, d, pivot) * pivot).isApprox(pivot, 1e-12));
}

}  // namespace
}  // namespace slam
