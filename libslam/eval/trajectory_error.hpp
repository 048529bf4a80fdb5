#pragma once
// Absolute trajectory error against ground truth, after the best rigid 4-DOF
// alignment (x, y, z shift and a rotation about z; closed form), as is standard —
// the pose graph's gauge is arbitrary up to that.
#include <Eigen/Core>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct TrajectoryError {
  double ate_rms = 0;            ///< [m] RMS 3-D position error after alignment
  double ate_max = 0;            ///< [m]
  double ate_rms_unaligned = 0;  ///< [m] without alignment
  int count = 0;
};

TrajectoryError trajectory_error(const std::vector<Eigen::Vector3d>& estimate,
                                 const std::vector<Eigen::Vector3d>& truth);

/// The same over navigation samples (x, y, -depth), sample i against truth sample i.
/// Precondition: nav.size() == truth.size().
TrajectoryError nav_trajectory_error(const std::vector<NavSample>& nav,
                                     const std::vector<NavSample>& truth);

}  // namespace slam
