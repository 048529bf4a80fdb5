#pragma once
// PCL's ICP, GICP and NDT as baselines ("pcl-icp", "pcl-gicp", "pcl-ndt"). PCL stays inside
// pcl_baselines.cpp, compiled only with BATHYSLAM_WITH_PCL. They report no covariance of their
// own: the result carries degenerate_variance on the diagonal.
#include <string>
#include <vector>

#include "registration/registration.hpp"

namespace slam {

/// Runs the named PCL method; failure set if unknown or not built.
RegistrationResult register_pcl(const PointCloud& target, const PointCloud& source,
                                const Eigen::Isometry3d& T_target_source_init,
                                const RegistrationSettings& settings);

}  // namespace slam
