#include "pipeline/factor_builder.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <vector>

namespace slam {
namespace {

// Adjoint of T^-1 for (translation, rotation) ordered tangent vectors: maps a left
// perturbation of T to the equivalent right perturbation.
Matrix6d adjoint_inverse(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d Rt = T.linear().transpose();
  Matrix6d A = Matrix6d::Zero();
  A.block<3, 3>(0, 0) = Rt;
  A.block<3, 3>(0, 3) = -Rt * skew(T.translation());
  A.block<3, 3>(3, 3) = Rt;
  return A;
}

}  // namespace

PoseGraphEdge odometry_edge(int i, int j, const Eigen::Isometry3d& T_world_i,
                            const Eigen::Isometry3d& T_world_j, double distance,
                            const OdometryConfig& c, double time_gap) {
  PoseGraphEdge e;
  e.from = i;
  e.to = j;
  e.T_from_to = T_world_i.inverse() * T_world_j;
  const double sxy = std::max(c.sigma_xy_min, c.sigma_xy_per_m * distance);
  const double syaw = deg2rad(std::max(0.01, c.sigma_yaw_per_sqrt_m * std::sqrt(distance)));
  const double srp = deg2rad(c.sigma_roll_pitch);
  Vector6d sigma;
  // The vertical reference of a surface vessel is the water surface, which moves with the tide
  // between two submaps logged far apart in time.
  const double sz = std::hypot(c.sigma_z, c.sigma_z_per_hour * time_gap / 3600.0);
  sigma << sxy, sxy, sz, srp, srp, syaw;
  e.information = sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  e.is_loop = false;
  e.label = "odom " + std::to_string(i) + "-" + std::to_string(j);
  return e;
}

Check check_registration(const RegistrationResult& reg, const Eigen::Isometry3d& T_init,
                         double source_overlap, const ValidationConfig& c) {
  std::ostringstream why;
  auto fail = [&](Verdict v) { return Check{v, why.str()}; };
  if (!reg.converged) {
    why << "did not converge" << (reg.failure.empty() ? "" : ": " + reg.failure);
    return fail(Verdict::kNoConvergence);
  }
  if (!reg.T_target_source.matrix().allFinite() || !reg.covariance.allFinite()) {
    why << "non-finite result";
    return fail(Verdict::kNonFinite);
  }
  const double need = c.min_inlier_ratio * std::max(0.05, source_overlap);
  if (reg.inlier_ratio < need) {
    why << "inlier ratio " << reg.inlier_ratio << " < " << need;
    return fail(Verdict::kFewInliers);
  }
  if (reg.rms_distance > c.max_rms_distance) {
    why << "rms distance " << reg.rms_distance << " m > " << c.max_rms_distance << " m";
    return fail(Verdict::kHighRms);
  }
  const Eigen::Isometry3d D = T_init.inverse() * reg.T_target_source;
  const double jump_t = D.translation().norm();
  const double jump_r = rad2deg(Eigen::AngleAxisd(D.linear()).angle());
  if (jump_t > c.max_translation_jump) {
    why << "moved " << jump_t << " m from dead reckoning (max " << c.max_translation_jump << ")";
    return fail(Verdict::kTranslationJump);
  }
  if (jump_r > c.max_rotation_jump) {
    why << "rotated " << jump_r << " deg from dead reckoning (max " << c.max_rotation_jump << ")";
    return fail(Verdict::kRotationJump);
  }
  return {};
}

Matrix6d factor_covariance(const RegistrationResult& reg, const ValidationConfig& c) {
  Matrix6d cov = 0.5 * (reg.covariance + reg.covariance.transpose()) * c.covariance_scale;
  Vector6d floor;
  const double r = deg2rad(c.min_sigma_rot);
  floor << c.min_sigma_xy, c.min_sigma_xy, c.min_sigma_z, r, r, r;
  cov += floor.cwiseAbs2().asDiagonal();
  return cov;
}

namespace {

// chi2 of each x, y, z, yaw difference under `cov`; passed, or why the first one fails.
Check basin_chi2(const std::vector<Eigen::Vector4d>& diffs, const Matrix6d& cov, double d,
                 double max_chi2) {
  const int idx[4] = {0, 1, 2, 5};
  Eigen::Matrix4d cov4;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) cov4(i, j) = cov(idx[i], idx[j]);
  const Eigen::Matrix4d info4 = cov4.inverse();
  for (const Eigen::Vector4d& e : diffs) {
    const double chi2 = e.dot(info4 * e);
    if (chi2 > max_chi2) {
      std::ostringstream why;
      why << "basin test: from a start " << d << " m away it converged " << e.head<3>().norm()
          << " m / " << rad2deg(std::abs(e[3])) << " deg apart (chi2 " << chi2 << ")";
      return {Verdict::kBasinMismatch, why.str()};
    }
  }
  return {};
}

}  // namespace

Check check_basin(PreparedCloud& target, PreparedCloud& source, const Eigen::Isometry3d& T_init,
                  const RegistrationResult& reg, const RegistrationSettings& settings,
                  const ValidationConfig& c, Matrix6d* spread_out) {
  if (spread_out) spread_out->setZero();
  if (c.basin_offset <= 0) return {};
  const double d = c.basin_offset;
  const Matrix6d cov = factor_covariance(reg, c);
  // x, y, z, yaw components of the left difference of each start's answer from `reg`.
  std::vector<Eigen::Vector4d> diffs;
  for (const Eigen::Vector3d& shift : {Eigen::Vector3d(d, d, 0), Eigen::Vector3d(-d, d, 0)}) {
    Eigen::Isometry3d start = T_init;
    start.pretranslate(shift);
    const RegistrationResult other = register_prepared(target, source, start, settings);
    if (!other.converged)
      return {Verdict::kBasinNoConvergence,
              "basin test: from a start " + std::to_string(d) + " m away it did not converge"};
    const Eigen::Isometry3d D = other.T_target_source * reg.T_target_source.inverse();
    Eigen::Vector4d e;
    e << D.translation(), rpy_of(D.linear())[2];
    diffs.push_back(e);
    if (!c.basin_covariance) {  // judged under the registration's own covariance, start by start
      Check why = basin_chi2({e}, cov, d, c.basin_max_chi2);
      if (!why.passed()) return why;
    }
  }
  if (!c.basin_covariance) return {};
  // The spread of the answers is itself a measured covariance.
  Eigen::Matrix4d spread = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector4d& e : diffs) spread += 0.5 * e * e.transpose();
  const double weakest =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(spread.topLeftCorner<2, 2>())
          .eigenvalues()
          .minCoeff();
  if (weakest > 0.25 * d * d) {
    std::ostringstream why;
    why << "basin test: no horizontal basin (answers from starts " << d << " m away spread "
        << std::sqrt(weakest) << " m in every horizontal direction)";
    return {Verdict::kNoHorizontalBasin, why.str()};
  }
  const int idx[4] = {0, 1, 2, 5};
  Matrix6d spread6 = Matrix6d::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) spread6(idx[i], idx[j]) = spread(i, j);
  Check why = basin_chi2(diffs, cov + spread6, d, c.basin_max_chi2);
  if (why.passed() && spread_out) *spread_out = spread6;
  return why;
}

PoseGraphEdge registration_edge(int target, int source, const RegistrationResult& reg,
                                const ValidationConfig& c) {
  Matrix6d cov_left = factor_covariance(reg, c);
  // A 4-DOF registration holds roll and pitch at the guess: their variance (rows 3 and 4,
  // uncorrelated with the rest) is a placeholder. Carried through the adjoint it reaches
  // x, y, z over the lever of the relative translation ([t]x dphi: 0.11 m and 1.9 rad give
  // 0.2 m in z) and, once a 4-DOF graph marginalises roll and pitch, dilutes the pair's
  // vertical information. A strip pair has nothing but that information, so there the
  // placeholder bypasses the transport. Other pairs keep the transport as it was: their
  // vertical is pinned by the odometry, and bypassing it there moved the simulated surveys'
  // nav ATE by under 1 mm but one random survey across the solution check's threshold
  // (docs/results.md, "Real overlapping passes").
  const bool unestimated_rp = reg.roll_pitch_held && reg.strip_degenerate &&
                              cov_left.block<2, 3>(3, 0).isZero(0) &&
                              cov_left.block<2, 1>(3, 5).isZero(0) && cov_left(3, 4) == 0;
  const Vector6d placeholder = cov_left.diagonal();
  if (unestimated_rp) cov_left(3, 3) = cov_left(4, 4) = 0;
  const Matrix6d A = adjoint_inverse(reg.T_target_source);
  Matrix6d cov_right = A * cov_left * A.transpose();
  if (unestimated_rp) {
    cov_right(3, 3) += placeholder(3);
    cov_right(4, 4) += placeholder(4);
  }
  PoseGraphEdge e;
  e.from = target;
  e.to = source;
  e.T_from_to = reg.T_target_source;
  // Symmetric inverse through the eigen-decomposition (the covariance is SPD after the floor).
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(0.5 * (cov_right + cov_right.transpose()));
  const Vector6d inv = es.eigenvalues().cwiseMax(1e-12).cwiseInverse();
  e.information = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
  e.is_loop = true;
  e.label = "reg " + std::to_string(target) + "-" + std::to_string(source);
  return e;
}

}  // namespace slam
