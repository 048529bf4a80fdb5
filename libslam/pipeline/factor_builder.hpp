#pragma once
// Turning survey facts into pose-graph factors: dead-reckoning odometry between
// consecutive submaps, and checked registrations between overlapping ones.
#include <string>

#include "config/pipeline_config.hpp"
#include "pipeline/verdict.hpp"

namespace slam {

class PreparedCloud;

/// Odometry factor i -> j from the DR anchor poses; sigmas grow with `distance` [m], the
/// vertical one also with `time_gap` [s] between the submaps (OdometryConfig::sigma_z_per_hour).
PoseGraphEdge odometry_edge(int i, int j, const Eigen::Isometry3d& T_world_i,
                            const Eigen::Isometry3d& T_world_j, double distance,
                            const OdometryConfig& config, double time_gap = 0);

/// Whether a registration may enter the graph (Check::passed) and, if not, why; the checks
/// run in the order convergence, finiteness, inliers, RMS, translation jump, rotation jump,
/// so a jump verdict means every earlier check passed.
/// `source_overlap` is the fraction of the source footprint shared with the target.
Check check_registration(const RegistrationResult& reg,
                         const Eigen::Isometry3d& T_target_source_init, double source_overlap,
                         const ValidationConfig& config);

/// The registration's covariance as its factor carries it: scaled by
/// covariance_scale and floored by min_sigma_* (left perturbation, target frame).
Matrix6d factor_covariance(const RegistrationResult& reg, const ValidationConfig& config);

/// Basin test (ValidationConfig::basin_offset): passed if registrations started
/// basin_offset away from `T_init` come back to `reg`, else why not. With
/// config.basin_covariance, `spread` (if given) receives the answers' spread about `reg`
/// (left perturbation, x, y, z, yaw; see ValidationConfig::basin_covariance).
Check check_basin(PreparedCloud& target, PreparedCloud& source, const Eigen::Isometry3d& T_init,
                  const RegistrationResult& reg, const RegistrationSettings& settings,
                  const ValidationConfig& config, Matrix6d* spread = nullptr);

/// Registration factor target -> source. The registration's covariance (left
/// perturbation in the target frame) is scaled, floored and moved into the
/// graph's right-error frame before inversion.
PoseGraphEdge registration_edge(int target, int source, const RegistrationResult& reg,
                                const ValidationConfig& config);

}  // namespace slam
