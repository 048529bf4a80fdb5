#pragma once
// The survey trajectory at ping resolution: knots every few seconds along the whole
// navigation (transits included), the pose of any time interpolated between two knots.
//
// Knot k (time t_k) holds [x, y, c, beta]: the vehicle's world position x, y [m], a
// correction c [m] of the pressure depth (z = z_dr + c) and a heading correction beta
// [rad, counter-clockwise: yaw = yaw_dr + beta, the compass bias]. Global states: the DVL
// speed-scale factor s (true increment = s * DR increment), the depth-sensor offset d [m]
// and the compass deviation (dc, ds) [rad]: a heading error dc cos h + ds sin h of the DR
// heading h (clockwise from north), the deviation of a magnetic compass or the speed error
// of a gyrocompass. The heading error at a time is b(t) = beta(t) + dc cos h + ds sin h.
//
// Interpolation at time t, u = (t - t_k) / (t_k+1 - t_k), in x, y, z, yaw (not SE(3): roll
// and pitch are the sensor's, and the soundings are already in the level vehicle frame):
//   p_xy(t) = (1-u) [p_k + R(beta_k + dev) (p_dr(t) - p_dr(t_k))]
//           +    u  [p_k+1 + R(beta_k+1 + dev) (p_dr(t) - p_dr(t_k+1))]
//   yaw(t)  = yaw_dr(t) + (1-u) beta_k + u beta_k+1 + dev,   dev = dc cos h(t) + ds sin h(t)
//   z(t)    = z_dr(t) + (1-u) c_k + u c_k+1
// so the dead reckoning's own shape between knots (turns, the sway of every ping) is kept,
// each knot pulling it by its own correction. The scale factor is not applied inside a knot
// interval (0.1 % of 15 m is 1.5 cm); the dead-reckoning factors carry it.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "core/survey.hpp"

namespace slam {

constexpr int kKnotSize = 4;  ///< x, y [m], c [m], beta [rad]

/// Where a time falls between two knots, with the dead reckoning there.
struct KnotInterp {
  int k = 0;                                     ///< between knots k and k+1
  double u = 0;                                  ///< [-] in [0, 1]
  Eigen::Vector2d d0 = Eigen::Vector2d::Zero();  ///< [m] p_dr(t) - p_dr(t_k)
  Eigen::Vector2d d1 = Eigen::Vector2d::Zero();  ///< [m] p_dr(t) - p_dr(t_k+1)
  double yaw_dr = 0;                             ///< [rad]
  double z_dr = 0;                               ///< [m] minus the DR depth
  double cos_h = 1, sin_h = 0;                   ///< of the DR heading (deviation terms)
};

/// World position of a point at q_vehicle (level vehicle frame: x forward, y port, z up)
/// seen from the pose at `w` (interpolation above). Templated for Ceres' automatic
/// differentiation; T = double gives the value.
template <class T>
void place_point(const KnotInterp& w, const T* knot0, const T* knot1, const T* deviation,
                 const Eigen::Vector3d& q_vehicle, T* p_world) {
  using std::cos;
  using std::sin;
  const T dev = deviation[0] * w.cos_h + deviation[1] * w.sin_h;
  const T u(w.u), v(1.0 - w.u);
  const T a0 = knot0[3] + dev, a1 = knot1[3] + dev;
  const T c0 = cos(a0), s0 = sin(a0), c1 = cos(a1), s1 = sin(a1);
  const T x = v * (knot0[0] + c0 * w.d0.x() - s0 * w.d0.y()) +
              u * (knot1[0] + c1 * w.d1.x() - s1 * w.d1.y());
  const T y = v * (knot0[1] + s0 * w.d0.x() + c0 * w.d0.y()) +
              u * (knot1[1] + s1 * w.d1.x() + c1 * w.d1.y());
  const T yaw = T(w.yaw_dr) + v * knot0[3] + u * knot1[3] + dev;
  const T cy = cos(yaw), sy = sin(yaw);
  p_world[0] = x + cy * q_vehicle.x() - sy * q_vehicle.y();
  p_world[1] = y + sy * q_vehicle.x() + cy * q_vehicle.y();
  p_world[2] = T(w.z_dr) + v * knot0[2] + u * knot1[2] + T(q_vehicle.z());
}

/// Dead reckoning between two consecutive knots, for the factors joining them.
struct KnotInterval {
  double dt = 0;                                 ///< [s]
  Eigen::Vector2d dp = Eigen::Vector2d::Zero();  ///< [m] DR increment
  /// [m] sum of cos h / sin h times the DR increments of the nav samples inside: the
  /// increment's derivative by the deviation terms is J (dc a_cos + ds a_sin), J = Rz(90 deg).
  Eigen::Vector2d a_cos = Eigen::Vector2d::Zero(), a_sin = Eigen::Vector2d::Zero();
  /// [s] integral of Rz(yaw_dr) dt: maps a vehicle-frame (forward, port) velocity bias to
  /// its world displacement over the interval.
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
};

class TrajectoryModel {
 public:
  /// Knots from the first to the last sample of `nav_dr` (at least two), about
  /// `knot_spacing` seconds apart (evenly spaced). States start at dead reckoning.
  TrajectoryModel(const std::vector<NavSample>& nav_dr, double knot_spacing);

  int knots() const { return static_cast<int>(times_.size()); }
  double knot_time(int k) const { return times_[k]; }
  const KnotInterval& interval(int k) const { return intervals_[k]; }
  /// Interpolation weights at time t (clamped to the knots' span).
  KnotInterp at(double t) const;

  /// Knot states from a corrected navigation (e.g. the submap graph's), same times as DR.
  void initialise(const std::vector<NavSample>& nav_init);

  /// The refined pose at time t as a nav sample (roll, pitch from dead reckoning).
  NavSample nav_at(double t) const;
  /// World point of q_vehicle at the pose of `w`.
  Eigen::Vector3d place(const KnotInterp& w, const Eigen::Vector3d& q_vehicle) const;

  // --- states (Ceres parameter blocks point into these) ---
  std::vector<std::array<double, kKnotSize>> knot;   ///< x, y, c, beta per knot
  std::vector<std::array<double, 2>> velocity_bias;  ///< [m/s] DVL bias (forward, port) per knot
  double scale = 1.0;                                ///< [-] true / DR speed
  double depth_offset = 0.0;                  ///< [m] reported minus true depth (z = z_dr + d)
  std::array<double, 2> deviation{0.0, 0.0};  ///< [rad] dc, ds

 private:
  std::vector<NavSample> nav_;  ///< dead reckoning
  std::vector<double> times_;
  std::vector<KnotInterval> intervals_;
  std::vector<NavSample> nav_at_knot_;  ///< DR at each knot time
};

}  // namespace slam
