#pragma once
// 95 % bounds of Gaussian errors: vertical 1.96 sigma; horizontal the radius of the circle
// that holds 95 % of a 2-D Gaussian with the given covariance (exact, not the circular
// approximation: 2.448 sigma when round, 1.960 sigma_major when flat).
#include <Eigen/Core>

namespace slam {

constexpr double kVertical95 = 1.959963985;  ///< two-sided 95 % of N(0, 1)

/// Radius r with P(|e| <= r) = 0.95 for e ~ N(0, C) in the plane [m for C in m^2].
double horizontal_radius_95(const Eigen::Matrix2d& C);

}  // namespace slam
