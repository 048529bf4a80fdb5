#pragma once
// Corrected navigation from optimised submap poses. Inside a submap's ping span
// the submap's rigid correction C = T_world_submap_opt * T_world_submap_dr^-1 is
// applied; between submaps (transits) the sample is corrected by both neighbouring
// submaps' corrections and the two poses are blended linearly in time (x, y, z, yaw).
#include <Eigen/Geometry>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct SubmapCorrection {
  double t_begin = 0, t_end = 0;  ///< [s] time span of the submap's pings
  Eigen::Isometry3d T_world_submap_dr = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_submap_opt = Eigen::Isometry3d::Identity();
};

/// One corrected sample per input sample. `corrections` sorted by time.
std::vector<NavSample> correct_navigation(const std::vector<NavSample>& nav,
                                          const std::vector<SubmapCorrection>& corrections);

}  // namespace slam
