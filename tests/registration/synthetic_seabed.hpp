#pragma once
// Synthetic seabed for registration tests: a gently sloping height field with a few
// 10 m wide Gaussian depressions (pockmarks), sampled on a jittered grid with noise.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/point_cloud.hpp"

namespace slam::test {

struct Pockmark {
  double x, y, depth, sigma;  ///< [m]
};

struct Seabed {
  std::vector<Pockmark> pockmarks = {{15, 12, 1.5, 2.5}, {34, 28, 2.0, 2.5}, {50, 10, 1.2, 2.0},
                                     {62, 30, 1.8, 3.0}, {42, 18, 1.0, 2.0}, {75, 15, 1.6, 2.5},
                                     {25, 32, 1.3, 2.0}, {88, 26, 1.4, 2.5}};
  double slope_x = 0.01, slope_y = -0.005;
  bool flat = false;  ///< a plane z = 0 instead
  double ripple = 0;  ///< [m] amplitude of sand waves (12 m x 17 m wavelengths), rough terrain

  double height(double x, double y) const {
    if (flat) return 0;
    double z = -20 + slope_x * x + slope_y * y +
               ripple * std::sin(2 * M_PI * x / 12.0) * std::cos(2 * M_PI * y / 17.0);
    for (const auto& p : pockmarks) {
      const double r2 = (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y);
      z -= p.depth * std::exp(-r2 / (2 * p.sigma * p.sigma));
    }
    return z;
  }
};

/// Points of [x0,x1] x [y0,y1] (world frame) on a jittered grid of `spacing` [m] with
/// Gaussian noise `noise` [m] on every axis, returned in the frame F given T_world_F.
inline PointCloud sample_seabed(
    const Seabed& bed, double x0, double x1, double y0, double y1, double spacing, double noise,
    std::mt19937& rng, const Eigen::Isometry3d& T_world_frame = Eigen::Isometry3d::Identity()) {
  std::uniform_real_distribution<double> jitter(-0.5 * spacing, 0.5 * spacing);
  std::normal_distribution<double> n(0.0, noise);
  const Eigen::Isometry3d T_frame_world = T_world_frame.inverse();
  PointCloud c;
  for (double x = x0; x <= x1; x += spacing)
    for (double y = y0; y <= y1; y += spacing) {
      const double px = x + jitter(rng), py = y + jitter(rng);
      const Eigen::Vector3d p(px + n(rng), py + n(rng), bed.height(px, py) + n(rng));
      c.points.push_back(T_frame_world * p);
    }
  return c;
}

/// Left-perturbation error d with T_true = exp(d) T_est (core/pose.hpp convention).
inline Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& T_true,
                                              const Eigen::Isometry3d& T_est) {
  const Eigen::Matrix3d dR = T_true.linear() * T_est.linear().transpose();
  Eigen::Matrix<double, 6, 1> d;
  d.head<3>() = T_true.translation() - dR * T_est.translation();
  const Eigen::AngleAxisd aa(dR);
  d.tail<3>() = aa.angle() * aa.axis();
  return d;
}

/// NEES over x, y, z, yaw of the error `e` (pose_error) under the 6 x 6 covariance `C`.
inline double nees4(const Eigen::Matrix<double, 6, 1>& e, const Eigen::Matrix<double, 6, 6>& C) {
  const int id[4] = {0, 1, 2, 5};
  Eigen::Matrix4d C4;
  Eigen::Vector4d e4;
  for (int i = 0; i < 4; ++i) {
    e4[i] = e[id[i]];
    for (int j = 0; j < 4; ++j) C4(i, j) = C(id[i], id[j]);
  }
  return e4.dot(C4.ldlt().solve(e4));
}

/// Two overlapping clouds of one seabed: the source sampled in its own frame, T_true the
/// target-from-source truth and T_init the registration's start.
struct CloudPair {
  PointCloud target, source;
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_init = Eigen::Isometry3d::Identity();
};

}  // namespace slam::test
