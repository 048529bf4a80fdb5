#include "filters/subsampling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"

namespace slam {

std::vector<bool> voxel_subsample_mask(const PointCloud& cloud, const VoxelSubsampleConfig& c) {
  const std::size_t n = cloud.size();
  std::vector<bool> keep(n, false);
  using Key = std::array<std::int64_t, 3>;
  std::vector<std::pair<Key, std::uint32_t>> order(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    order[i] = {Key{static_cast<std::int64_t>(std::floor(p.x() / c.size)),
                    static_cast<std::int64_t>(std::floor(p.y() / c.size)),
                    static_cast<std::int64_t>(std::floor(p.z() / c.size))},
                i};
  }
  std::sort(order.begin(), order.end());  // by voxel, then index: deterministic
  for (std::size_t a = 0; a < n;) {
    std::size_t b = a;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    while (b < n && order[b].first == order[a].first) centroid += cloud.points[order[b++].second];
    centroid /= static_cast<double>(b - a);
    std::uint32_t best = order[a].second;
    double best_d = (cloud.points[best] - centroid).squaredNorm();
    for (std::size_t k = a + 1; k < b; ++k) {
      const double d = (cloud.points[order[k].second] - centroid).squaredNorm();
      if (d < best_d) best_d = d, best = order[k].second;
    }
    keep[best] = true;
    a = b;
  }
  return keep;
}

std::vector<bool> uniform_subsample_mask(const PointCloud& cloud, const UniformSubsampleConfig& c) {
  std::vector<bool> keep(cloud.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i % static_cast<std::size_t>(c.step) == 0;
  return keep;
}

void validate(const VoxelSubsampleConfig& c, const char* prefix) {
  if (!(c.size > 0)) throw ConfigError(std::string(prefix) + "size", "must be positive");
}
void validate(const UniformSubsampleConfig& c, const char* prefix) {
  if (c.step < 1) throw ConfigError(std::string(prefix) + "step", "must be at least 1");
}

}  // namespace slam
