// bench_filters without PCL (BATHYSLAM_BENCH_PCL off): the baselines report "not built".
#include "baselines/pcl_filters.hpp"

namespace slam::bench {

bool have_pcl() { return false; }
std::vector<bool> pcl_sor_mask(const std::vector<Eigen::Vector3d>& points, int, double) {
  return std::vector<bool>(points.size(), true);
}
std::vector<Eigen::Vector3d> pcl_mls(const std::vector<Eigen::Vector3d>& points, double, int,
                                     double, int) {
  return points;
}

}  // namespace slam::bench
