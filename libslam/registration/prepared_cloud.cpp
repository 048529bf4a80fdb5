#include "registration/prepared_cloud.hpp"

namespace slam {

PreparedCloud::PreparedCloud(const PointCloud& cloud, double voxel_size)
    : voxel_size_(voxel_size), input_size_(cloud.size()) {
  for (std::size_t i = 0; i < cloud.size() && first_non_finite_ < 0; ++i)
    if (!cloud.points[i].allFinite()) first_non_finite_ = static_cast<long>(i);
  // A cloud with a non-finite point is refused by every registration: not downsampled.
  if (first_non_finite_ < 0) cloud_ = voxel_downsample(cloud, voxel_size);
  tree_ = std::make_unique<KdTree>(cloud_.points);
}

SurfaceModel& PreparedCloud::surfaces(const SurfaceParams& p) {
  std::unique_ptr<SurfaceModel>& m = models_[p];
  if (!m)
    m = std::make_unique<SurfaceModel>(cloud_.points, *tree_, p.num_neighbors, p.plane_epsilon,
                                       p.voxel, p.support_floor);
  return *m;
}

}  // namespace slam
