#include "registration/registration_covariance.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "registration/factors.hpp"

namespace slam {
namespace {

// d = A d' for the pivot shift: rho = rho' + [c]x phi'.
Matrix6d pivot_adjoint(const Eigen::Vector3d& c) {
  Matrix6d A = Matrix6d::Identity();
  A.topRightCorner<3, 3>() = skew(c);
  return A;
}

// The rows and columns `active` of M.
Eigen::MatrixXd restricted(const Matrix6d& M, const std::vector<int>& active) {
  const int n = static_cast<int>(active.size());
  Eigen::MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) R(i, j) = M(active[i], active[j]);
  return R;
}

// M_model raised to M_blocks wherever that is larger (over the active coordinates): in the
// basis that whitens M_model, M_blocks' eigenvalues below 1 are clamped to 1.
Matrix6d larger_meat(const Matrix6d& M_model, const Matrix6d& M_blocks,
                     const std::vector<int>& active) {
  const int n = static_cast<int>(active.size());
  const Eigen::MatrixXd A = restricted(M_model, active), B = restricted(M_blocks, active);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ea(A);
  const double amax = ea.eigenvalues().maxCoeff();
  if (!(amax > 0)) return M_model;
  Eigen::VectorXd s = ea.eigenvalues().cwiseMax(1e-12 * amax).cwiseSqrt();
  const Eigen::MatrixXd S = ea.eigenvectors() * s.asDiagonal();  // A = S S^T
  const Eigen::MatrixXd Sinv = s.cwiseInverse().asDiagonal() * ea.eigenvectors().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ew(Sinv * B * Sinv.transpose());
  const Eigen::VectorXd w = ew.eigenvalues().cwiseMax(1.0);
  const Eigen::MatrixXd R =
      S * ew.eigenvectors() * w.asDiagonal() * ew.eigenvectors().transpose() * S.transpose();
  Matrix6d out = M_model;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out(active[i], active[j]) = 0.5 * (R(i, j) + R(j, i));
  return out;
}

// Cluster-robust meat: K / (K - 1) sum_k g_k g_k^T over blocks x blocks cells along the
// horizontal principal axes of the points; zero when fewer than two cells are occupied.
Matrix6d block_meat(const std::vector<PlaneObservation>& pairs, const std::vector<RowVector6d>& J,
                    const Eigen::Vector3d& pivot, int blocks) {
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p : pairs) {
    const Eigen::Vector2d d = (p.q - pivot).head<2>();
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  const Eigen::Matrix2d axes = es.eigenvectors();  // columns: principal directions
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const auto& p : pairs) {
    const Eigen::Vector2d u = axes.transpose() * (p.q - pivot).head<2>();
    lo = lo.cwiseMin(u);
    hi = hi.cwiseMax(u);
  }
  const Eigen::Vector2d cell = ((hi - lo) / blocks).cwiseMax(1e-9);
  std::vector<Vector6d> g(static_cast<std::size_t>(blocks * blocks), Vector6d::Zero());
  std::vector<char> used(g.size(), 0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector2d u = axes.transpose() * (pairs[i].q - pivot).head<2>() - lo;
    const int a = std::clamp(static_cast<int>(u[0] / cell[0]), 0, blocks - 1);
    const int b = std::clamp(static_cast<int>(u[1] / cell[1]), 0, blocks - 1);
    g[a * blocks + b] += J[i].transpose() * pairs[i].residual;
    used[a * blocks + b] = 1;
  }
  Matrix6d M = Matrix6d::Zero();
  int k = 0;
  for (std::size_t c = 0; c < g.size(); ++c)
    if (used[c]) M += g[c] * g[c].transpose(), ++k;
  if (k < 2) return Matrix6d::Zero();
  return M * (static_cast<double>(k) / (k - 1));
}

}  // namespace

Eigen::MatrixXd held_basis(const std::vector<Vector6d>& held, const std::vector<int>& active,
                           const std::vector<double>& scale) {
  const int n = static_cast<int>(active.size());
  std::vector<Eigen::VectorXd> cols;
  for (const Vector6d& h : held) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = h(active[i]) * scale[i];
    for (const Eigen::VectorXd& c : cols) v -= c.dot(v) * c;  // Gram-Schmidt
    if (v.norm() > 1e-9) cols.push_back(v.normalized());
  }
  Eigen::MatrixXd out(n, cols.size());
  for (std::size_t k = 0; k < cols.size(); ++k) out.col(k) = cols[k];
  return out;
}

Eigen::MatrixXd complement_basis(const Eigen::MatrixXd& held, int n) {
  if (held.cols() == 0) return Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - held * held.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P);  // eigenvalues 0 (held) and 1
  return es.eigenvectors().rightCols(n - held.cols());
}

RegistrationCovariance sandwich_covariance(const Matrix6d& H, const Matrix6d& M,
                                           const Eigen::Vector3d& pivot, double lever,
                                           const CovarianceOptions& options) {
  RegistrationCovariance out;
  const double L = std::max(lever, 1.0);
  Vector6d dscale;
  dscale << 1, 1, 1, L, L, L;
  const Matrix6d Dinv = dscale.cwiseInverse().asDiagonal();
  // Scaled coordinates u = D d'.
  const Matrix6d Hs = Dinv * H * Dinv;
  const Matrix6d Ms = Dinv * M * Dinv;
  std::vector<int> active =
      options.four_dof ? std::vector<int>{0, 1, 2, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
  const int n = static_cast<int>(active.size());
  const Eigen::MatrixXd Ha = restricted(Hs, active), Ma = restricted(Ms, active);
  // Held directions (scaled, active coordinates) and an orthonormal basis B of the rest:
  // the eigen-directions are those of H restricted to B; the held ones are degenerate.
  std::vector<double> scale_a(n);
  for (int i = 0; i < n; ++i) scale_a[i] = dscale(active[i]);
  const Eigen::MatrixXd Hr = held_basis(options.held, active, scale_a);
  const Eigen::MatrixXd B = complement_basis(Hr, n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B.transpose() * Ha * B);
  const int nb = static_cast<int>(B.cols()), nh = static_cast<int>(Hr.cols());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd V(n, n);
  lambda.head(nb) = es.eigenvalues();
  V.leftCols(nb) = B * es.eigenvectors();
  V.rightCols(nh) = Hr;
  const double lmax = std::max(nb > 0 ? lambda.head(nb).maxCoeff() : 0.0, 0.0);
  Eigen::MatrixXd cov_a = Eigen::MatrixXd::Zero(n, n);
  std::vector<int> good;
  for (int k = 0; k < n; ++k) {
    const bool degenerate = k >= nb || !(lambda(k) > options.degeneracy_ratio * lmax) || lmax <= 0;
    if (!degenerate) {
      good.push_back(k);
      continue;
    }
    const double var = k < nb && lambda(k) > 0
                           ? std::max(options.degenerate_variance, 1.0 / lambda(k))
                           : options.degenerate_variance;
    cov_a += var * V.col(k) * V.col(k).transpose();
    Vector6d u = Vector6d::Zero();
    for (int i = 0; i < n; ++i) u(active[i]) = V(i, k);
    Vector6d d = pivot_adjoint(pivot) * (Dinv * u);
    out.degenerate_directions.push_back(d.normalized());
  }
  if (!good.empty()) {
    Eigen::MatrixXd Vg(n, good.size());
    Eigen::VectorXd inv(good.size());
    for (std::size_t g = 0; g < good.size(); ++g) {
      Vg.col(g) = V.col(good[g]);
      inv(g) = 1.0 / lambda(good[g]);
    }
    const Eigen::MatrixXd core = inv.asDiagonal() * (Vg.transpose() * Ma * Vg) * inv.asDiagonal();
    cov_a += Vg * core * Vg.transpose();
  }
  Matrix6d cov_s = Matrix6d::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cov_s(active[i], active[j]) = cov_a(i, j);
  const Matrix6d A = pivot_adjoint(pivot);
  Matrix6d cov = A * (Dinv * cov_s * Dinv) * A.transpose();
  // Unestimated roll and pitch (4-DOF): large and uncorrelated, added after the pivot shift
  // so that they do not leak into x, y, z.
  if (options.four_dof)
    for (int i : {3, 4}) cov(i, i) = options.degenerate_variance / (L * L);
  cov = 0.5 * (cov + cov.transpose()) * options.scale;
  out.covariance = cov;
  const Matrix6d Ainv = pivot_adjoint(-pivot);
  out.information = Ainv.transpose() * H * Ainv;
  return out;
}

RegistrationCovariance point_to_plane_covariance(const std::vector<PlaneObservation>& pairs,
                                                 bool censi, const CovarianceOptions& options) {
  RegistrationCovariance out;
  if (pairs.empty()) {
    out.covariance = Matrix6d::Identity() * options.degenerate_variance;
    return out;
  }
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  for (const auto& p : pairs) pivot += p.q;
  pivot /= static_cast<double>(pairs.size());
  double lever2 = 0, sum_r2 = 0;
  Matrix6d H = Matrix6d::Zero();
  std::vector<RowVector6d> J(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    lever2 += (pairs[i].q - pivot).squaredNorm();
    sum_r2 += pairs[i].residual * pairs[i].residual;
    J[i] = pairs[i].normal.transpose() * point_jacobian(pairs[i].q, pivot);
    H += J[i].transpose() * J[i];
  }
  const int dof = options.four_dof ? 4 : 6;
  const double n = static_cast<double>(pairs.size());
  const double sigma2 = sum_r2 / std::max(1.0, n - dof);
  Matrix6d M = sigma2 * H;
  if (censi) {
    // Source noise: independent per pair. Target noise: shared by all pairs of one target point.
    M = 0.5 * sigma2 * H;
    std::unordered_map<int, RowVector6d> by_target;
    by_target.reserve(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      auto [it, inserted] = by_target.emplace(pairs[i].target_index, J[i]);
      if (!inserted) it->second += J[i];
    }
    // Sum in index order so the result does not depend on hash iteration order.
    std::vector<std::pair<int, RowVector6d>> groups(by_target.begin(), by_target.end());
    std::sort(groups.begin(), groups.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& g : groups) M += 0.5 * sigma2 * g.second.transpose() * g.second;
  }
  if (options.blocks > 0) {
    const std::vector<int> active =
        options.four_dof ? std::vector<int>{0, 1, 2, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
    M = larger_meat(M, block_meat(pairs, J, pivot, options.blocks), active);
  }
  out = sandwich_covariance(H, M, pivot, std::sqrt(lever2 / n), options);
  out.residual_variance = sigma2;
  return out;
}

}  // namespace slam
