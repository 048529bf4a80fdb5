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
//   p_xy(t) = (1-u) [p_k + R(beta_k) (d_k(t) + J (dc A_k^cos(t) + ds A_k^sin(t)))]
//           +    u  [p_k+1 + R(beta_k+1) (d_k+1(t) + J (dc A_k+1^cos(t) + ds A_k+1^sin(t)))]
//   yaw(t)  = yaw_dr(t) + (1-u) beta_k + u beta_k+1 + dev,   dev = dc cos h(t) + ds sin h(t)
//   z(t)    = z_dr(t) + (1-u) c_k + u c_k+1
// with d_j(t) = p_dr(t) - p_dr(t_j) the DR displacement from knot j and A_j^cos(t) its
// increments weighted by cos h along the DR path (A^sin by sin h), J = Rz(90 deg): the
// deviation rotates every DR increment by its own heading's term (small angle), as the
// dead-reckoning factors do, not the whole displacement by the deviation at t (in a turn
// the heading and so the deviation change within a knot interval: up to 0.5 deg over
// 15 m, i.e. several cm). The dead reckoning's own shape between knots (turns, the sway of
// every ping) is kept, each knot pulling it by its own correction. The scale factor is not
// applied inside a knot interval: its linear part cancels between the two knots' terms;
// the dead-reckoning factors carry it.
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
  /// [m] A_k^cos(t), A_k^sin(t): the DR increments from t_k to t weighted by cos h / sin h
  Eigen::Vector2d a0_cos = Eigen::Vector2d::Zero(), a0_sin = Eigen::Vector2d::Zero();
  /// [m] the same from t_k+1 to t (minus those from t to t_k+1)
  Eigen::Vector2d a1_cos = Eigen::Vector2d::Zero(), a1_sin = Eigen::Vector2d::Zero();
  double yaw_dr = 0;            ///< [rad]
  double z_dr = 0;              ///< [m] minus the DR depth
  double cos_h = 1, sin_h = 0;  ///< of the DR heading (deviation terms)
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
  // DR displacement from each knot with its increments turned by their deviation (J e).
  const T e0x = w.d0.x() - (deviation[0] * w.a0_cos.y() + deviation[1] * w.a0_sin.y());
  const T e0y = w.d0.y() + (deviation[0] * w.a0_cos.x() + deviation[1] * w.a0_sin.x());
  const T e1x = w.d1.x() - (deviation[0] * w.a1_cos.y() + deviation[1] * w.a1_sin.y());
  const T e1y = w.d1.y() + (deviation[0] * w.a1_cos.x() + deviation[1] * w.a1_sin.x());
  const T c0 = cos(knot0[3]), s0 = sin(knot0[3]), c1 = cos(knot1[3]), s1 = sin(knot1[3]);
  const T x = v * (knot0[0] + c0 * e0x - s0 * e0y) + u * (knot1[0] + c1 * e1x - s1 * e1y);
  const T y = v * (knot0[1] + s0 * e0x + c0 * e0y) + u * (knot1[1] + s1 * e1x + c1 * e1y);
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
  /// [m] per DR sample, the increments before it weighted by cos h / sin h (prefix sums)
  std::vector<Eigen::Vector2d> cum_cos_, cum_sin_;
  /// The prefix sums at time t (linear within a DR step, as the position is).
  void cumulative_at(double t, Eigen::Vector2d& a_cos, Eigen::Vector2d& a_sin) const;
};

}  // namespace slam
