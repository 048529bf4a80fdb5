#pragma once
// Subsampling that keeps original soundings (so a mask can be applied to parallel data,
// e.g. the same soundings placed with another navigation):
//  - voxel: one point per cubic voxel of edge `size`, the one nearest the voxel's centroid;
//  - uniform: every `step`-th point in stream (ping, beam) order.
#include <vector>

#include "core/point_cloud.hpp"

namespace slam {

struct VoxelSubsampleConfig {
  double size = 0.5;  ///< [m] voxel edge
};

struct UniformSubsampleConfig {
  int step = 2;  ///< [points] keep one in `step`
};

std::vector<bool> voxel_subsample_mask(const PointCloud& cloud, const VoxelSubsampleConfig& config);
std::vector<bool> uniform_subsample_mask(const PointCloud& cloud,
                                         const UniformSubsampleConfig& config);

void validate(const VoxelSubsampleConfig& config, const char* prefix);
void validate(const UniformSubsampleConfig& config, const char* prefix);

}  // namespace slam
