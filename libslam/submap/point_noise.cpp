#include "submap/point_noise.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/pose.hpp"

namespace slam {

void validate(const PointNoiseConfig& c) {
  const std::pair<const char*, double> sigmas[] = {
      {"range_sigma", c.range_sigma},           {"range_sigma_rel", c.range_sigma_rel},
      {"beam_angle_sigma", c.beam_angle_sigma}, {"along_sigma", c.along_sigma},
      {"attitude_sigma", c.attitude_sigma},     {"xy_per_m", c.xy_per_m},
      {"xy_per_sqrt_m", c.xy_per_sqrt_m},       {"yaw_sigma", c.yaw_sigma},
      {"yaw_per_sqrt_m", c.yaw_per_sqrt_m},     {"depth_sigma", c.depth_sigma}};
  for (const auto& [key, v] : sigmas)
    if (!(v >= 0) || !std::isfinite(v))
      throw ConfigError(std::string("point_noise.") + key, "must be a finite value >= 0");
  if (c.range_sigma + c.range_sigma_rel <= 0)
    throw ConfigError("point_noise.range_sigma",
                      "range_sigma and range_sigma_rel are both 0: "
                      "the covariances would be singular along the beam");
}

Eigen::Matrix3d sonar_covariance(const Eigen::Vector3d& p, const PointNoiseConfig& c) {
  // Beam in the across-track plane: p = (along, -R sin(theta), -R cos(theta)).
  const double R = std::hypot(p.y(), p.z());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C(0, 0) = c.along_sigma * c.along_sigma;
  if (R > 0) {
    const Eigen::Vector3d u(0, p.y() / R, p.z() / R);   // along the beam
    const Eigen::Vector3d g(0, -u.z() * R, u.y() * R);  // d p / d theta (R times the normal)
    const double sr = c.range_sigma + c.range_sigma_rel * R;
    const double sa = deg2rad(c.beam_angle_sigma);
    C += sr * sr * u * u.transpose() + sa * sa * g * g.transpose();
  }
  if (c.attitude_sigma > 0) {
    // Roll and pitch errors turn the point about the transducer: d p = omega x p.
    const double s = deg2rad(c.attitude_sigma);
    Eigen::Matrix<double, 3, 2> J;
    J.col(0) = Eigen::Vector3d::UnitX().cross(p);
    J.col(1) = Eigen::Vector3d::UnitY().cross(p);
    C += s * s * J * J.transpose();
  }
  return C;
}

Eigen::Matrix3d dead_reckoning_covariance(double d, const Eigen::Vector3d& lever,
                                          const PointNoiseConfig& c) {
  d = std::abs(d);
  const double w = deg2rad(c.yaw_per_sqrt_m);
  const double vxy = c.xy_per_m * c.xy_per_m * d * d + c.xy_per_sqrt_m * c.xy_per_sqrt_m * d +
                     w * w * d * d * d / 3.0;
  const double vyaw = std::pow(deg2rad(c.yaw_sigma), 2) + w * w * d;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C(0, 0) = C(1, 1) = vxy;
  C(2, 2) = 2 * c.depth_sigma * c.depth_sigma;
  const Eigen::Vector3d t(-lever.y(), lever.x(), 0);  // d p / d yaw
  C += vyaw * t * t.transpose();
  return C;
}

SubmapPingFrames submap_ping_frames(const Submap& m, const Survey& survey,
                                    const std::vector<NavSample>& nav) {
  const std::size_t first = m.span.first_ping, last = m.span.last_ping;
  SubmapPingFrames f;
  f.track_from_anchor.assign(last - first + 1, 0.0);
  f.T_submap_vehicle.resize(last - first + 1);
  const Eigen::Isometry3d T_submap_world = m.T_world_submap.inverse();
  Eigen::Vector2d prev(0, 0);
  for (std::size_t k = first; k <= last; ++k) {
    const NavSample v = interpolate_nav(nav, survey.pings[k].time);
    const Eigen::Vector2d xy(v.x, v.y);
    if (k > first)
      f.track_from_anchor[k - first] = f.track_from_anchor[k - first - 1] + (xy - prev).norm();
    prev = xy;
    f.T_submap_vehicle[k - first] = T_submap_world * vehicle_pose(v);
  }
  const double s_anchor = f.track_from_anchor[m.span.anchor_ping - first];
  for (double& s : f.track_from_anchor) s -= s_anchor;
  return f;
}

void attach_point_covariances(Submap& m, const Survey& survey, const std::vector<NavSample>& nav,
                              const PointNoiseConfig& c) {
  const std::size_t n = m.cloud.size();
  if (m.ping_of_point.size() != n)
    throw InputError("submap " + std::to_string(m.span.id) +
                     ": ping of every point is needed for point covariances");
  const SubmapPingFrames frames = submap_ping_frames(m, survey, nav);
  const std::size_t first = m.span.first_ping, last = m.span.last_ping;
  m.cloud.sensor_covariances.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = m.ping_of_point[i];
    if (k < first || k > last)
      throw InputError("submap " + std::to_string(m.span.id) + ": point " + std::to_string(i) +
                       " names ping " + std::to_string(k) + " outside the submap");
    const Eigen::Isometry3d& T = frames.T_submap_vehicle[k - first];
    const Eigen::Vector3d& p = m.cloud.points[i];
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d p_vehicle = R.transpose() * (p - T.translation());
    Eigen::Vector3d lever = p - T.translation();
    lever.z() = 0;
    m.cloud.sensor_covariances[i] =
        R * sonar_covariance(p_vehicle, c) * R.transpose() +
        dead_reckoning_covariance(frames.track_from_anchor[k - first], lever, c);
  }
}

}  // namespace slam
