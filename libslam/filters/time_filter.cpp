#include "filters/time_filter.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "registration/kdtree.hpp"
#include "registration/parallel.hpp"

namespace slam {

std::vector<bool> time_filter_mask(const PointCloud& cloud,
                                   const std::vector<std::uint32_t>& ping_of_point,
                                   const TimeFilterConfig& c, int threads) {
  const std::size_t n = cloud.size();
  std::vector<bool> keep(n, true);
  // Rank of every point's ping among the distinct pings of the stream.
  std::vector<std::uint32_t> pings(ping_of_point.begin(), ping_of_point.end());
  std::sort(pings.begin(), pings.end());
  pings.erase(std::unique(pings.begin(), pings.end()), pings.end());
  const int num_pings = static_cast<int>(pings.size());
  if (num_pings <= c.pings) return keep;  // too short a stream to judge
  std::vector<int> rank(n);
  for (std::size_t i = 0; i < n; ++i)
    rank[i] = static_cast<int>(std::lower_bound(pings.begin(), pings.end(), ping_of_point[i]) -
                               pings.begin());
  const KdTree tree(cloud.points);
  std::vector<char> ok(n, 1);
  parallel_chunks((n + kParallelChunk - 1) / kParallelChunk, threads, [&](std::size_t chunk) {
    std::vector<int> near;
    const std::size_t end = std::min(n, (chunk + 1) * kParallelChunk);
    for (std::size_t i = chunk * kParallelChunk; i < end; ++i) {
      const int r = rank[i];
      // Window [lo, hi] of ranks, own rank excluded: previous `pings`, completed forward.
      const int lo = std::max(0, r - c.pings);
      const int hi = r >= c.pings ? r - 1 : c.pings;
      tree.radius(cloud.points[i], c.radius, &near);
      int support = 0;
      for (int j : near) {
        const int rj = rank[j];
        if (rj != r && rj >= lo && rj <= hi && ++support >= c.min_support) break;
      }
      ok[i] = support >= c.min_support;
    }
  });
  for (std::size_t i = 0; i < n; ++i) keep[i] = ok[i] != 0;
  return keep;
}

void validate(const TimeFilterConfig& c, const char* prefix) {
  const std::string p(prefix);
  if (c.pings < 1) throw ConfigError(p + "pings", "must be at least 1");
  if (!(c.radius > 0)) throw ConfigError(p + "radius", "must be positive");
  if (c.min_support < 1) throw ConfigError(p + "min_support", "must be at least 1");
}

}  // namespace slam
