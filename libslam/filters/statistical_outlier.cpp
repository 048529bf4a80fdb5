#include "filters/statistical_outlier.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "registration/kdtree.hpp"
#include "registration/parallel.hpp"

namespace slam {

std::vector<bool> statistical_outlier_mask(const PointCloud& cloud,
                                           const StatisticalOutlierConfig& c, int threads) {
  const std::size_t n = cloud.size();
  std::vector<bool> keep(n, true);
  if (n < static_cast<std::size_t>(c.k) + 2) return keep;
  const KdTree tree(cloud.points);
  std::vector<double> mean_dist(n);
  std::vector<int> neighbours(n * c.k, -1);
  parallel_chunks((n + kParallelChunk - 1) / kParallelChunk, threads, [&](std::size_t chunk) {
    std::vector<int> idx(c.k + 1);
    std::vector<double> d2(c.k + 1);
    const std::size_t end = std::min(n, (chunk + 1) * kParallelChunk);
    for (std::size_t i = chunk * kParallelChunk; i < end; ++i) {
      const int found = tree.knn(cloud.points[i], c.k + 1, idx.data(), d2.data());
      double s = 0;
      int m = 0;
      for (int j = 0; j < found && m < c.k; ++j) {
        if (idx[j] == static_cast<int>(i)) continue;  // the point itself
        s += std::sqrt(d2[j]);
        neighbours[i * c.k + m++] = idx[j];
      }
      mean_dist[i] = m ? s / m : 0;
    }
  });
  // Density-normalised: a point's mean distance over the mean of its neighbours' mean
  // distances (~1 on the seabed at any beam spacing, large for an isolated return).
  std::vector<double> ratio(n, 1.0);
  parallel_for(n, threads, [&](std::size_t i) {
    double s = 0;
    int m = 0;
    for (int q = 0; q < c.k; ++q)
      if (const int j = neighbours[i * c.k + q]; j >= 0) s += mean_dist[j], ++m;
    if (m && s > 0) ratio[i] = mean_dist[i] / (s / m);
  });
  double sum = 0, sum2 = 0;
  for (double r : ratio) sum += r, sum2 += r * r;
  const double mu = sum / n;
  const double sigma = std::sqrt(std::max(0.0, sum2 / n - mu * mu));
  const double limit = std::max(c.min_ratio, mu + c.n_sigma * sigma);
  for (std::size_t i = 0; i < n; ++i) keep[i] = ratio[i] <= limit;
  return keep;
}
void validate(const StatisticalOutlierConfig& c, const char* prefix) {
  const std::string p(prefix);
  if (c.k < 1) throw ConfigError(p + "k", "must be at least 1");
  if (!(c.n_sigma > 0)) throw ConfigError(p + "n_sigma", "must be positive");
  if (!(c.min_ratio >= 1)) throw ConfigError(p + "min_ratio", "must be at least 1");
}

}  // namespace slam
