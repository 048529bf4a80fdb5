#pragma once
// Per-point covariances of a submap's soundings, for the probabilistic registrations
// (picp, semi-picp): the sonar's own noise (range, beam pointing across and along track,
// attitude) plus the dead-reckoning error accumulated between the point's ping and the
// submap's anchor ping (the submap frame), both expressed in the submap frame.
//
// Dead-reckoning model, for a ping separated from the anchor by d metres of track:
//   horizontal position, per axis: (xy_per_m * d)^2 + xy_per_sqrt_m^2 * d
//                                  + yaw_per_sqrt_m^2 * d^3 / 3        [m^2]
//     (scale error; integrated velocity noise; the lateral walk a heading random walk
//      integrates to);
//   heading: yaw_sigma^2 + yaw_per_sqrt_m^2 * d  [rad^2], acting on the beam's horizontal
//     lever arm from the vehicle;
//   depth: 2 * depth_sigma^2 (the ping's and the anchor's pressure noise).
// A constant heading bias or compass deviation turns the whole submap rigidly and is not
// part of it: the pose graph estimates that. Defaults match the simulator's DVL/INS
// (sim/dead_reckoning.hpp at 1.5 m/s, 5 Hz) and sonar (sim/mbes_model.hpp).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/survey.hpp"
#include "submap/submap.hpp"

namespace slam {

/// When the submap builder attaches per-point covariances: auto (only when the
/// registration method uses them: picp, semi-picp), always, never.
enum class CovarianceAttach { kAuto, kAlways, kNever };
template <>
struct EnumNames<CovarianceAttach> {
  static const std::vector<std::pair<CovarianceAttach, const char*>>& list() {
    static const std::vector<std::pair<CovarianceAttach, const char*>> l = {
        {CovarianceAttach::kAuto, "auto"},
        {CovarianceAttach::kAlways, "always"},
        {CovarianceAttach::kNever, "never"}};
    return l;
  }
};

struct PointNoiseConfig {
  CovarianceAttach attach = CovarianceAttach::kAuto;
  // --- sonar ---
  double range_sigma = 0.02;       ///< [m] constant part of the range noise
  double range_sigma_rel = 0.001;  ///< [-] part proportional to the range
  double beam_angle_sigma = 0.04;  ///< [deg] across-track pointing
  double along_sigma = 0.01;       ///< [m] along-track position of the sounding in the beam
  double attitude_sigma = 0.0;     ///< [deg] roll and pitch noise per ping
  // --- dead reckoning between the ping and the anchor ---
  double xy_per_m = 0.001;        ///< [m/m] e.g. the DVL scale error
  double xy_per_sqrt_m = 0.011;   ///< [m/sqrt(m)] integrated velocity noise
  double yaw_sigma = 0.01;        ///< [deg] heading noise per ping
  double yaw_per_sqrt_m = 0.012;  ///< [deg/sqrt(m)] random walk of the heading error
  double depth_sigma = 0.02;      ///< [m] pressure-depth noise per ping
};

/// Throws ConfigError naming the key (prefix "point_noise.") on a bad value.
void validate(const PointNoiseConfig& config);

/// Sonar covariance [m^2] of the sounding at `p_vehicle` (vehicle frame: x forward, y port,
/// z up, the transducer at the origin).
Eigen::Matrix3d sonar_covariance(const Eigen::Vector3d& p_vehicle, const PointNoiseConfig& config);

/// Dead-reckoning covariance [m^2], in the submap frame, of a sounding `d` metres of track
/// from the anchor whose horizontal lever arm from the vehicle is `lever_submap` (submap
/// frame).
Eigen::Matrix3d dead_reckoning_covariance(double d, const Eigen::Vector3d& lever_submap,
                                          const PointNoiseConfig& config);

/// The vehicle pose of every ping of a submap's span in the submap frame, and its track
/// distance from the anchor ping [m] (negative before it), from the navigation `nav` the
/// submap was built with. Index k - span.first_ping.
struct SubmapPingFrames {
  std::vector<double> track_from_anchor;  ///< [m]
  std::vector<Eigen::Isometry3d> T_submap_vehicle;
};
SubmapPingFrames submap_ping_frames(const Submap& submap, const Survey& survey,
                                    const std::vector<NavSample>& nav);

/// Fills submap.cloud.sensor_covariances (one per point: sonar + dead reckoning, submap
/// frame) from the pings in `submap.ping_of_point` and the navigation `nav` the cloud was
/// built with. Points must still be where make_submap put them (filters that drop points
/// are fine; smoothing moves them by centimetres, which does not matter here).
void attach_point_covariances(Submap& submap, const Survey& survey,
                              const std::vector<NavSample>& nav, const PointNoiseConfig& config);

}  // namespace slam
