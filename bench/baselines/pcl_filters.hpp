#pragma once
// PCL's statistical outlier removal and moving least squares on our clouds, for
// bench_filters to time next to ours (PCL stays in pcl_filters.cpp).
#include <Eigen/Core>
#include <vector>

namespace slam::bench {

/// True if the benchmark was built with PCL (BATHYSLAM_BENCH_PCL).
bool have_pcl();

/// pcl::StatisticalOutlierRemoval (mean_k, stddev_mult): keep-mask over `points`.
std::vector<bool> pcl_sor_mask(const std::vector<Eigen::Vector3d>& points, int mean_k,
                               double stddev_mult);

/// pcl::MovingLeastSquares (no upsampling, no normals, weight exp(-d^2 / gauss_sq), search
/// radius [m], polynomial order): the projected points in input order (a point PCL
/// dropped for too few neighbours stays where it was).
std::vector<Eigen::Vector3d> pcl_mls(const std::vector<Eigen::Vector3d>& points, double radius,
                                     int order, double gauss_sq, int threads);

}  // namespace slam::bench
