#include "filters/spike_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace slam {

std::vector<bool> spike_mask(const PointCloud& cloud, const SpikeFilterConfig& c) {
  std::vector<bool> keep(cloud.size(), true);
  if (cloud.empty()) return keep;
  std::vector<std::pair<std::int64_t, std::uint32_t>> order(cloud.size());
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / c.cell_size));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / c.cell_size));
    order[i] = {static_cast<std::int64_t>((static_cast<std::uint64_t>(ix) << 32) |
                                          (static_cast<std::uint64_t>(iy) & 0xffffffffULL)),
                i};
  }
  std::sort(order.begin(), order.end());
  std::vector<double> z, dev;
  for (std::size_t a = 0; a < order.size();) {
    std::size_t b = a;
    while (b < order.size() && order[b].first == order[a].first) ++b;
    if (static_cast<int>(b - a) >= c.min_cell_points) {
      z.clear();
      for (std::size_t k = a; k < b; ++k) z.push_back(cloud.points[order[k].second].z());
      dev = z;
      std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
      const double med = z[z.size() / 2];
      for (double& d : dev) d = std::abs(d - med);
      std::vector<double> tmp = dev;
      std::nth_element(tmp.begin(), tmp.begin() + tmp.size() / 2, tmp.end());
      const double thr = std::max(c.min_deviation, c.k_mad * 1.4826 * tmp[tmp.size() / 2]);
      for (std::size_t k = a; k < b; ++k)
        if (dev[k - a] > thr) keep[order[k].second] = false;
    }
    a = b;
  }
  return keep;
}

std::size_t apply_mask(const std::vector<bool>& keep, PointCloud& cloud,
                       std::vector<std::uint32_t>* parallel) {
  std::size_t w = 0;
  const bool cov = cloud.has_sensor_covariances();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!keep[i]) continue;
    cloud.points[w] = cloud.points[i];
    if (cov) cloud.sensor_covariances[w] = cloud.sensor_covariances[i];
    if (parallel) (*parallel)[w] = (*parallel)[i];
    ++w;
  }
  const std::size_t removed = cloud.size() - w;
  cloud.points.resize(w);
  if (cov) cloud.sensor_covariances.resize(w);
  if (parallel) parallel->resize(w);
  return removed;
}

}  // namespace slam
