#include "uncertainty/sounding_uncertainty.hpp"

#include <cmath>

#include "core/error.hpp"
#include "uncertainty/horizontal_95.hpp"

namespace slam {

Eigen::Matrix3d sound_speed_covariance(const Eigen::Vector3d& p, const UncertaintyConfig& c) {
  // Beam in the across-track plane: p = (along, -R sin(theta), -R cos(theta)).
  const double R = std::hypot(p.y(), p.z());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  if (!(R > 0)) return C;
  const Eigen::Vector3d u(0, p.y() / R, p.z() / R);   // along the beam
  const Eigen::Vector3d g(0, -u.z() * R, u.y() * R);  // d p / d theta
  const double cos_theta = std::max(0.05, std::abs(u.z()));
  const double tan_theta = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta)) / cos_theta;
  const double s_range = R * c.sound_speed_sigma / c.sound_speed;                  // [m]
  const double s_angle = tan_theta * c.surface_sound_speed_sigma / c.sound_speed;  // [rad]
  C += s_range * s_range * u * u.transpose() + s_angle * s_angle * g * g.transpose();
  return C;
}

SoundingUncertainty sounding_uncertainty(const Submap& m, const Survey& survey,
                                         const Eigen::Isometry3d& T_world_submap,
                                         const Matrix6d& pose_cov, const PointNoiseConfig& sonar,
                                         const UncertaintyConfig& c) {
  const std::size_t n = m.cloud.size();
  if (m.ping_of_point.size() != n)
    throw InputError("submap " + std::to_string(m.span.id) +
                     ": the ping of every sounding is needed for its uncertainty");
  const SubmapPingFrames frames = submap_ping_frames(m, survey, survey.nav);
  const std::size_t first = m.span.first_ping, last = m.span.last_ping;
  const Eigen::Matrix3d R_ws = T_world_submap.linear();
  double var_z_extra = c.water_level_sigma * c.water_level_sigma;  // common vertical terms
  const double var_heave = c.platform == Platform::kShip ? c.heave_sigma * c.heave_sigma : 0.0;
  SoundingUncertainty u;
  u.thu.resize(n), u.tvu.resize(n), u.var_z_shared.resize(n), u.var_z_own.resize(n),
      u.var_h.resize(n);
  u.var_h_own.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = m.ping_of_point[i];
    if (k < first || k > last)
      throw InputError("submap " + std::to_string(m.span.id) + ": sounding " + std::to_string(i) +
                       " names ping " + std::to_string(k) + " outside the submap");
    const Eigen::Isometry3d& T_sv = frames.T_submap_vehicle[k - first];
    const Eigen::Vector3d& p = m.cloud.points[i];
    const Eigen::Matrix3d R_sv = T_sv.linear();
    const Eigen::Vector3d p_vehicle = R_sv.transpose() * (p - T_sv.translation());
    Eigen::Vector3d lever = p - T_sv.translation();
    lever.z() = 0;
    // Inside the submap frame: the sounding's own errors and the drift since the anchor.
    const Eigen::Matrix3d C_own_s =
        R_sv * (sonar_covariance(p_vehicle, sonar) + sound_speed_covariance(p_vehicle, c)) *
        R_sv.transpose();
    const Eigen::Matrix3d C_dr_s =
        dead_reckoning_covariance(frames.track_from_anchor[k - first], lever, sonar);
    // The submap's pose: dp = dt + drot x (p_world - t) = [I, -[r]x] delta.
    const Eigen::Vector3d r = R_ws * p;
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;
    const Eigen::Matrix3d C_shared =
        J * pose_cov * J.transpose() + R_ws * C_dr_s * R_ws.transpose();
    const Eigen::Matrix3d C_own = R_ws * C_own_s * R_ws.transpose();
    const Eigen::Matrix3d C = C_shared + C_own;
    const double vz_shared = C_shared(2, 2) + var_z_extra, vz_own = C_own(2, 2) + var_heave;
    u.thu[i] = static_cast<float>(horizontal_radius_95(C.topLeftCorner<2, 2>()));
    u.tvu[i] = static_cast<float>(kVertical95 * std::sqrt(vz_shared + vz_own));
    u.var_z_shared[i] = static_cast<float>(vz_shared);
    u.var_z_own[i] = static_cast<float>(vz_own);
    u.var_h[i] = static_cast<float>(0.5 * (C(0, 0) + C(1, 1)));
    u.var_h_own[i] = static_cast<float>(0.5 * (C_own(0, 0) + C_own(1, 1)));
  }
  return u;
}

}  // namespace slam
