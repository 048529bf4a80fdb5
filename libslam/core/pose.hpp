#pragma once
// SE(3) helpers and the navigation conventions of the whole project.
//
// World frame: local east (x), north (y), up (z), metres.
// Vehicle frame: x forward, y port, z up (right-handed). Heading h is in degrees
// clockwise from north, so the yaw about +z is  yaw = pi/2 - h  (radians).
// A sounding (along, across, depth) of the interchange format is the vehicle-frame
// point (along, -across, -depth).
#include <Eigen/Geometry>
#include <cmath>

namespace slam {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

/// Wrap an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0) a += 2.0 * kPi;
  return a - kPi;
}
inline double heading_to_yaw(double heading_deg) {
  return wrap_angle(kPi / 2 - deg2rad(heading_deg));
}
inline double yaw_to_heading(double yaw) {
  double h = rad2deg(kPi / 2 - yaw);
  h = std::fmod(h, 360.0);
  return h < 0 ? h + 360.0 : h;
}

/// Rotation from roll (x), pitch (y), yaw (z), applied as Rz(yaw) Ry(pitch) Rx(roll).
inline Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}
/// Inverse of rotation_rpy: returns (roll, pitch, yaw).
inline Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

/// x, y, z [m], roll, pitch, yaw [rad] -> isometry.
inline Eigen::Isometry3d make_pose(double x, double y, double z, double roll, double pitch,
                                   double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_rpy(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}
/// Isometry -> (x, y, z, roll, pitch, yaw) [m, rad].
inline Vector6d pose_vector(const Eigen::Isometry3d& T) {
  Vector6d v;
  v.head<3>() = T.translation();
  v.tail<3>() = rpy_of(T.linear());
  return v;
}

/// Skew-symmetric matrix [v]x.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// SO(3) exponential map (Rodrigues).
inline Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}
/// SO(3) logarithm.
inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Left update used by every optimiser here, delta = (rho, phi):
///   R <- exp(phi) R,   t <- exp(phi) t + rho.
/// The rotation turns the pose about the world origin and rho is added after it; this is
/// the left perturbation on SO(3) x R^3, not the SE(3) exponential (whose translation part
/// would be V(phi) rho). Covariances "of the left perturbation" are over this delta.
inline Eigen::Isometry3d se3_left_update(const Eigen::Isometry3d& T, const Vector6d& delta) {
  Eigen::Isometry3d out = T;
  out.linear() = so3_exp(delta.tail<3>()) * T.linear();
  out.translation() = so3_exp(delta.tail<3>()) * T.translation() + delta.head<3>();
  return out;
}

/// Planar (4-DOF) pose: x, y, z [m], yaw [rad]; roll = pitch = 0.
struct Pose4 {
  double x = 0, y = 0, z = 0, yaw = 0;
  Eigen::Isometry3d iso() const { return make_pose(x, y, z, 0, 0, yaw); }
  static Pose4 from(const Eigen::Isometry3d& T) {
    const Vector6d v = pose_vector(T);
    return {v[0], v[1], v[2], v[5]};
  }
};

}  // namespace slam
