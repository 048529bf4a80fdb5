#include "baselines/pcl_filters.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

namespace slam::bench {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3d>& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  c->reserve(points.size());
  for (const Eigen::Vector3d& p : points)
    c->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z())));
  return c;
}

}  // namespace

bool have_pcl() { return true; }

std::vector<bool> pcl_sor_mask(const std::vector<Eigen::Vector3d>& points, int mean_k,
                               double stddev_mult) {
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(to_pcl(points));
  sor.setMeanK(mean_k);
  sor.setStddevMulThresh(stddev_mult);
  pcl::Indices kept;
  sor.filter(kept);
  std::vector<bool> keep(points.size(), false);
  for (const auto i : kept) keep[static_cast<std::size_t>(i)] = true;
  return keep;
}

std::vector<Eigen::Vector3d> pcl_mls(const std::vector<Eigen::Vector3d>& points, double radius,
                                     int order, double gauss_sq, int threads) {
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ> mls;
  mls.setInputCloud(to_pcl(points));
  mls.setSearchMethod(
      pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  mls.setSearchRadius(radius);
  mls.setSqrGaussParam(gauss_sq);
  mls.setPolynomialOrder(order);
  mls.setComputeNormals(false);
  mls.setNumberOfThreads(static_cast<unsigned>(threads));
  pcl::PointCloud<pcl::PointXYZ> out;
  mls.process(out);
  // One output point per input point it kept (no upsampling): back to the input's order,
  // the points PCL dropped (too few neighbours) left where they were.
  std::vector<Eigen::Vector3d> q = points;
  const auto& from = mls.getCorrespondingIndices()->indices;
  for (std::size_t j = 0; j < out.size() && j < from.size(); ++j)
    q[static_cast<std::size_t>(from[j])] = Eigen::Vector3d(out[j].x, out[j].y, out[j].z);
  return q;
}

}  // namespace slam::bench
