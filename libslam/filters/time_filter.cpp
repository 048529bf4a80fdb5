#include "filters/time_filter.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "filters/grid_index.hpp"
#include "spatial/kdtree.hpp"

namespace slam {

std::vector<bool> time_filter_mask(const PointCloud& cloud,
                                   const std::vector<std::uint32_t>& ping_of_point,
                                   const TimeFilterConfig& c, int threads, NeighbourSearch search) {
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
  const double r2 = c.radius * c.radius;
  std::vector<char> ok(n, 1);
  // Window [lo, hi] of ranks around rank r, r itself excluded: the previous `pings`,
  // completed forward at the start of the stream.
  const auto window = [&](int r) {
    return std::pair<int, int>(std::max(0, r - c.pings), r >= c.pings ? r - 1 : c.pings);
  };
  if (search == NeighbourSearch::kdtree) {
    const KdTree tree(cloud.points);
    parallel_chunks((n + kParallelChunk - 1) / kParallelChunk, threads, [&](std::size_t chunk) {
      std::vector<int> near;
      const std::size_t end = std::min(n, (chunk + 1) * kParallelChunk);
      for (std::size_t i = chunk * kParallelChunk; i < end; ++i) {
        const int r = rank[i];
        const auto [lo, hi] = window(r);
        tree.radius(cloud.points[i], c.radius, &near);
        int support = 0;
        for (int j : near) {
          const int rj = rank[j];
          if (rj != r && rj >= lo && rj <= hi && ++support >= c.min_support) break;
        }
        ok[i] = support >= c.min_support;
      }
    });
  } else {
    // Columns of one radius, each holding its points by ping rank: the support of a point
    // is searched only among the points of its window's pings in the 3 x 3 columns around it.
    const GridIndex index(cloud.points, c.radius, &rank);
    parallel_for(n, threads, [&](std::size_t i) {
      const int r = rank[i];
      const auto [lo, hi] = window(r);
      const Eigen::Vector3d& p = cloud.points[i];
      const Eigen::Vector2i v = index.column_of(p);
      int support = 0;
      for (int dy = -1; dy <= 1 && support < c.min_support; ++dy)
        for (int dx = -1; dx <= 1 && support < c.min_support; ++dx) {
          const GridIndex::Span s = index.points_in(v + Eigen::Vector2i(dx, dy));
          const int* it =
              std::lower_bound(s.begin, s.end, lo, [&](int j, int x) { return rank[j] < x; });
          for (; it != s.end && rank[*it] <= hi; ++it)
            if (rank[*it] != r && (cloud.points[*it] - p).squaredNorm() <= r2 &&
                ++support >= c.min_support)
              break;
        }
      ok[i] = support >= c.min_support;
    });
  }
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
