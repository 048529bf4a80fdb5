#pragma once
// Total propagated uncertainty of every sounding of a submap placed at a pose with a known
// covariance (first order, in the style of Hare's model; docs/uncertainty.md):
//   world point p = t + R (T_submap_vehicle * p_vehicle), so with the pose's left world
//   perturbation (dt, drot) and the errors of everything inside the submap frame,
//   C_p = J C_pose J^T + R (C_dr + R_sv (C_sonar + C_sound_speed) R_sv^T) R^T
//         + (heave, water level on z)
//   J = [I, -[p - t]x]: the lever arm of yaw (and of roll and pitch, 6-DOF) on the beam.
// THU is the 95 % radius of C_p's horizontal block, TVU 1.96 sqrt(C_p(z, z)).
// C_sonar's range and beam-angle terms are replaced by the sonar's own per-beam detection
// uncertainty where the beam carries one (Beam::sigma_vertical, sigma_horizontal: .kmall).
#include <Eigen/Geometry>
#include <vector>

#include "core/pose.hpp"
#include "core/survey.hpp"
#include "submap/point_noise.hpp"
#include "submap/submap.hpp"
#include "uncertainty/uncertainty_config.hpp"

namespace slam {

/// Per sounding of one submap (same order as submap.cloud.points). The vertical variance is
/// split into the part shared with the other soundings of nearby pings (pose and dead
/// reckoning: one error for a whole swath) and the part that is independent per sounding
/// (sonar, sound speed, heave), which the grid needs to combine soundings correctly.
struct SoundingUncertainty {
  std::vector<float> thu, tvu;      ///< [m] at 95 %
  std::vector<float> var_z_shared;  ///< [m^2] pose + dead reckoning since the anchor
  std::vector<float> var_z_own;     ///< [m^2] sonar, sound speed, heave
  std::vector<float> var_h;         ///< [m^2] horizontal variance per axis (trace / 2)
  std::vector<float> var_h_own;     ///< [m^2] its sonar-only part
  /// soundings whose detection uncertainty came from the sonar (.kmall), not the model
  std::size_t from_detection = 0;
};

/// Covariance [m^2] of a vehicle-frame sounding p_vehicle (transducer at the origin) from
/// sound-speed errors, first order: the mean-profile error scales the range (dR = R dc / c),
/// the error at the transducer steers the beam of a flat array (Snell: d theta = tan(theta)
/// dc_s / c, theta the beam angle from vertical).
Eigen::Matrix3d sound_speed_covariance(const Eigen::Vector3d& p_vehicle,
                                       const UncertaintyConfig& config);

/// The uncertainty of every sounding of `submap` (built with survey.nav, its ping_of_point
/// set) placed at T_world_submap whose covariance is `pose_covariance` (posegraph/marginals).
SoundingUncertainty sounding_uncertainty(const Submap& submap, const Survey& survey,
                                         const Eigen::Isometry3d& T_world_submap,
                                         const Matrix6d& pose_covariance,
                                         const PointNoiseConfig& sonar,
                                         const UncertaintyConfig& config);

}  // namespace slam
