#pragma once
// The ICP family on one Levenberg-Marquardt loop: nearest-neighbour correspondences within
// the gate, optional trimming and robust weights, Gauss-Newton normal equations reduced
// deterministically in parallel, LM damping, convergence on the update size.
#include <Eigen/Geometry>
#include <vector>

#include "registration/point_features.hpp"
#include "registration/registration.hpp"
#include "spatial/kdtree.hpp"

namespace slam {

enum class IcpFactorType {
  kPointToPoint,  ///< "icp"
  kPointToPlane,  ///< "point-to-plane"
  kGicp,          ///< "gicp" (plane-to-plane)
  kPicp,          ///< "picp": chi^2-gated Mahalanobis matching, noise-weighted point-to-plane
  kSemiPicp,      ///< "semi-picp": the same matching, closed-form (Kabsch) minimisation
  kNdt,           ///< "ndt": point-to-distribution, overlapping cells (target_surfaces' blocks)
};

/// Clouds and their search structures, from the PreparedClouds of register_prepared().
struct IcpProblem {
  const std::vector<Eigen::Vector3d>* target = nullptr;
  const KdTree* target_tree = nullptr;
  SurfaceModel* target_surfaces = nullptr;
  const std::vector<Eigen::Vector3d>* source = nullptr;
  SurfaceModel* source_surfaces = nullptr;  ///< GICP only
  /// PICP / semi-PICP per-point sensor covariances [m^2]; when absent, the noise is taken
  /// from the data: the smallest eigenvalue of the matched target patch, per cloud.
  const std::vector<Eigen::Matrix3d>* target_noise = nullptr;
  const std::vector<Eigen::Matrix3d>* source_noise = nullptr;
};

/// Least-squares rigid transform (Kabsch/Umeyama, no scale) mapping p_i onto f_i; 4-DOF:
/// yaw and translation only.
Eigen::Isometry3d closed_form_alignment(const std::vector<Eigen::Vector3d>& p,
                                        const std::vector<Eigen::Vector3d>& f, bool four_dof);

/// Runs the loop and fills the result (transform, statistics, H, covariance), except time_s.
RegistrationResult align_icp_family(IcpFactorType type, const IcpProblem& problem,
                                    const Eigen::Isometry3d& T_target_source_init,
                                    const RegistrationSettings& settings);

}  // namespace slam
