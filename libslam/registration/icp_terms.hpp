#pragma once
// The ICP family's error terms, one struct per factor, as the optimisation loop in
// icp_family.cpp uses them (internal to registration/; the residuals and Jacobians themselves
// are in factors.hpp). Every term answers the same questions about a source point i and its
// matched target point j at the pose T:
//   match(c, q, ...)      which target point q = T p_i is paired with (nearest, or NDT's cell)
//   weigh(c, T, i, j, W)  (kWeighted terms) the 3x3 information held fixed during a step
//   error(c, T, i, j)     its squared (whitened) residual, -1 if the pair is unusable
//   add(c, T, i, j, w, pivot, sys)  its contribution, IRLS weight w, to the normal equations
// and states kResidualDim (the residual's dimension, for the residual variance),
// kSourceSurfaces (GICP's source covariances) and needs_target_surfaces(settings).
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "registration/factors.hpp"
#include "registration/icp_family.hpp"
#include "registration/robust_kernel.hpp"

namespace slam::icp {

/// Gauss-Newton normal equations of a set of pairs (a parallel reduction's accumulator).
struct LinearSystem {
  Matrix6d H = Matrix6d::Zero();
  Matrix6d Hp = Matrix6d::Zero();  ///< point-to-plane information, for the degeneracy test
  Vector6d b = Vector6d::Zero();
  double cost = 0;  ///< robust cost of the pairs at the linearisation point
  std::size_t n = 0;
  LinearSystem& operator+=(const LinearSystem& o) {
    H += o.H;
    Hp += o.Hp;
    b += o.b;
    cost += o.cost;
    n += o.n;
    return *this;
  }
};

/// Source-indexed correspondence state of one iteration.
struct PairSet {
  std::vector<int> target;      ///< matched target index or -1
  std::vector<double> sq_dist;  ///< [m^2] Euclidean
  std::vector<double> e2;       ///< squared (whitened) residual norm, < 0 if unusable
  std::vector<std::uint8_t> kept;
  std::vector<int> kept_list;      ///< source indices with kept[i], ascending
  std::vector<Eigen::Matrix3d> W;  ///< kWeighted terms: weight at the matching pose
  std::size_t found = 0, num_kept = 0;
};

/// What a term reads: the clouds and their surfaces, the settings, this iteration's pairs.
struct TermContext {
  const IcpProblem& p;
  const RegistrationSettings& s;
  const PairSet& pairs;
  const Eigen::Vector3d& source(std::size_t i) const { return (*p.source)[i]; }
  const Eigen::Vector3d& target(int j) const { return (*p.target)[j]; }
  const LocalSurface& target_surface(int j) const { return p.target_surfaces->at(j); }
  int nearest(const Eigen::Vector3d& q, double max_sq, double* sq, int hint) const {
    return p.target_tree->nearest(q, max_sq, sq, hint);
  }
};

/// Adds a scalar point-to-plane residual against the target patch (mean, normal) with
/// inverse variance iv: the plane fitted to the neighbourhood, not the noisy matched point.
inline void add_plane_residual(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i,
                               int j, double w, double iv, const Eigen::Vector3d& pivot,
                               RobustKernel kernel, LinearSystem& sys) {
  const LocalSurface& st = c.target_surface(j);
  const Eigen::Vector3d& nt = st.normal;
  const double r = PointToPlaneFactor::residual(T, c.source(i), st.mean, nt);
  const RowVector6d J = PointToPlaneFactor::jacobian(T, c.source(i), nt, pivot);
  sys.H.noalias() += (w * iv) * J.transpose() * J;
  sys.b.noalias() += (w * iv * r) * J.transpose();
  sys.cost += robust_cost(kernel, r * r * iv, c.s.kernel_scale);
}

/// Adds a 3-D residual r = T p_i - anchor with the information W held for the step.
inline void add_weighted_residual(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i,
                                  const Eigen::Vector3d& anchor, const Eigen::Matrix3d& W, double w,
                                  const Eigen::Vector3d& pivot, RobustKernel kernel,
                                  LinearSystem& sys) {
  const Eigen::Vector3d r = GicpFactor::residual(T, c.source(i), anchor);
  const Matrix36d J = GicpFactor::jacobian(T, c.source(i), pivot);
  const Eigen::Matrix<double, 6, 3> JtW = J.transpose() * W;
  sys.H.noalias() += w * JtW * J;
  sys.b.noalias() += w * JtW * r;
  sys.cost += robust_cost(kernel, r.dot(W * r), c.s.kernel_scale);
}

/// Matching by the nearest target point within the gate, and no held weight: the default of
/// every term but NDT's (which matches by cell) and the weighted ones.
struct NearestMatch {
  static int match(const TermContext& c, const Eigen::Vector3d& q, double max_sq, double* sq,
                   int hint) {
    return c.nearest(q, max_sq, sq, hint);
  }
  static void weigh(const TermContext&, const Eigen::Isometry3d&, std::size_t, int,
                    Eigen::Matrix3d*) {}
};

/// "icp": r = T p_s - p_t. Surfaces only for the degeneracy test and the support gate.
struct PointToPointTerm : NearestMatch {
  static constexpr int kResidualDim = 3;
  static constexpr bool kWeighted = false, kSourceSurfaces = false;
  static bool needs_target_surfaces(const RegistrationSettings& s) {
    return s.degeneracy_aware || s.surface_support_gate > 0;
  }
  static double error(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j) {
    return PointToPointFactor::residual(T, c.source(i), c.target(j)).squaredNorm();
  }
  static void add(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j, double w,
                  const Eigen::Vector3d& pivot, RobustKernel kernel, LinearSystem& sys) {
    const Eigen::Vector3d r = PointToPointFactor::residual(T, c.source(i), c.target(j));
    const Matrix36d J = PointToPointFactor::jacobian(T, c.source(i), pivot);
    sys.H.noalias() += w * J.transpose() * J;
    sys.b.noalias() += w * J.transpose() * r;
    sys.cost += robust_cost(kernel, r.squaredNorm(), c.s.kernel_scale);
  }
};

/// "point-to-plane": r = n_t . (T p_s - mean_t) against the matched target patch.
struct PointToPlaneTerm : NearestMatch {
  static constexpr int kResidualDim = 1;
  static constexpr bool kWeighted = false, kSourceSurfaces = false;
  static bool needs_target_surfaces(const RegistrationSettings&) { return true; }
  static double error(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j) {
    const LocalSurface& st = c.target_surface(j);
    if (!st.valid) return -1;
    const double r = PointToPlaneFactor::residual(T, c.source(i), st.mean, st.normal);
    return r * r;
  }
  static void add(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j, double w,
                  const Eigen::Vector3d& pivot, RobustKernel kernel, LinearSystem& sys) {
    add_plane_residual(c, T, i, j, w, 1.0, pivot, kernel, sys);
  }
};

/// "gicp" (plane-to-plane): the point-to-point residual weighed by (C_t + R C_s R^T)^-1,
/// the weight taken at the matching pose and held during the steps (Segal et al. 2009).
struct GicpTerm : NearestMatch {
  static constexpr int kResidualDim = 3;
  static constexpr bool kWeighted = true, kSourceSurfaces = true;
  static bool needs_target_surfaces(const RegistrationSettings&) { return true; }
  static void weigh(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j,
                    Eigen::Matrix3d* W) {
    const LocalSurface& ss = c.p.source_surfaces->at(static_cast<int>(i));
    if (ss.valid) *W = GicpFactor::weight(T, ss.covariance, c.target_surface(j).covariance);
  }
  static double error(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j) {
    const LocalSurface& st = c.target_surface(j);
    const LocalSurface& ss = c.p.source_surfaces->at(static_cast<int>(i));
    if (!st.valid || !ss.valid) return -1;
    const Eigen::Vector3d r = GicpFactor::residual(T, c.source(i), c.target(j));
    return r.dot(c.pairs.W[i] * r);
  }
  static void add(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j, double w,
                  const Eigen::Vector3d& pivot, RobustKernel kernel, LinearSystem& sys) {
    add_weighted_residual(c, T, i, c.target(j), c.pairs.W[i], w, pivot, kernel, sys);
  }
};

/// Inverse of a cell's sample covariance with eigenvalues floored at 1% of the largest
/// (Magnusson's regularisation), rebuilt from the patch's normal and in-plane axes.
inline Eigen::Matrix3d ndt_information(const LocalSurface& s) {
  const Eigen::Vector3d a1 = s.support.row(0).transpose(), a2 = s.support.row(1).transpose();
  const double l1 = 1.0 / a1.squaredNorm(), l2 = 1.0 / a2.squaredNorm();
  const double floor = 0.01 * std::max(l1, l2);
  const double l0 = std::max(s.normal_variance, floor);
  const Eigen::Vector3d v1 = a1.normalized(), v2 = a2.normalized();
  return s.normal * s.normal.transpose() / l0 + v1 * v1.transpose() / std::max(l1, floor) +
         v2 * v2.transpose() / std::max(l2, floor);
}

/// "ndt": point-to-distribution against the (overlapping, 3x3x3-voxel) cell containing the
/// transformed point.
struct NdtTerm {
  static constexpr int kResidualDim = 3;
  static constexpr bool kWeighted = true, kSourceSurfaces = false;
  static bool needs_target_surfaces(const RegistrationSettings&) { return true; }
  static int match(const TermContext& c, const Eigen::Vector3d& q, double, double* sq, int) {
    const int j = c.p.target_surfaces->point_in_voxel_of(q);
    if (j >= 0) *sq = (q - c.target(j)).squaredNorm();
    return j;
  }
  static void weigh(const TermContext& c, const Eigen::Isometry3d&, std::size_t, int j,
                    Eigen::Matrix3d* W) {
    const LocalSurface& st = c.target_surface(j);
    if (st.valid) *W = ndt_information(st);
  }
  static double error(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j) {
    const LocalSurface& st = c.target_surface(j);
    if (!st.valid) return -1;
    const Eigen::Vector3d r = T * c.source(i) - st.mean;
    return r.dot(c.pairs.W[i] * r);
  }
  static void add(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j, double w,
                  const Eigen::Vector3d& pivot, RobustKernel kernel, LinearSystem& sys) {
    add_weighted_residual(c, T, i, c.target_surface(j).mean, c.pairs.W[i], w, pivot, kernel, sys);
  }
};

/// "picp" and "semi-picp": the point-to-plane residual whitened by the sensor noise of both
/// clouds, pairs gated by their Mahalanobis distance from the target patch (chi2_gate).
struct PicpTerm : NearestMatch {
  static constexpr int kResidualDim = 1;
  static constexpr bool kWeighted = false, kSourceSurfaces = false;
  static bool needs_target_surfaces(const RegistrationSettings&) { return true; }
  /// Variance of the point-to-plane residual along n from the sensor model (both clouds);
  /// without per-point covariances, from the data: twice the patch's normal variance.
  static double variance(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j,
                         const Eigen::Vector3d& n) {
    if (!c.p.source_noise || !c.p.target_noise)
      return std::max(2.0 * c.target_surface(j).normal_variance, 1e-8);
    const Eigen::Matrix3d& R = T.linear();
    const Eigen::Matrix3d C = R * (*c.p.source_noise)[i] * R.transpose() + (*c.p.target_noise)[j];
    return std::max(n.dot(C * n), 1e-12);
  }
  // Along the normal by the sensor noise, in the plane by the patch extent; pairs beyond the
  // chi^2 gate are rejected.
  static double error(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j) {
    const LocalSurface& st = c.target_surface(j);
    if (!st.valid) return -1;
    const Eigen::Vector3d q = T * c.source(i);
    const double r = st.normal.dot(q - st.mean);
    const double d2 = r * r / variance(c, T, i, j, st.normal);
    if (d2 + (st.support * (q - st.mean)).squaredNorm() > c.s.chi2_gate) return -1;
    return d2;
  }
  static void add(const TermContext& c, const Eigen::Isometry3d& T, std::size_t i, int j, double w,
                  const Eigen::Vector3d& pivot, RobustKernel kernel, LinearSystem& sys) {
    const double iv = 1.0 / variance(c, T, i, j, c.target_surface(j).normal);
    add_plane_residual(c, T, i, j, w, iv, pivot, kernel, sys);
  }
};

}  // namespace slam::icp
