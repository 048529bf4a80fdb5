#include "filters/statistical_outlier.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "filters/grid_index.hpp"
#include "spatial/kdtree.hpp"

namespace slam {

namespace {

// Each point's k nearest other points and their mean distance.
struct NearestK {
  int k = 0;
  std::vector<double> mean_dist;  // [m]
  std::vector<int> idx;           // k per point, -1 where fewer were found

  // Point i's neighbours from `found` results of a k + 1 nearest query (itself among them).
  void record(std::size_t i, int found, const int* nidx, const double* d2) {
    double s = 0;
    int m = 0;
    for (int j = 0; j < found && m < k; ++j) {
      if (nidx[j] == static_cast<int>(i)) continue;  // the point itself
      s += std::sqrt(d2[j]);
      idx[i * k + m++] = nidx[j];
    }
    mean_dist[i] = m ? s / m : 0;
  }
};

// One k + 1 nearest pass over the points `which`; returns those `knn` could not settle.
template <class Knn>
std::vector<std::size_t> knn_pass(const PointCloud& cloud, const std::vector<std::size_t>& which,
                                  int threads, const Knn& knn, NearestK& nk) {
  const int kq = nk.k + 1;
  std::vector<char> unsettled(which.size(), 0);
  parallel_chunks((which.size() + kParallelChunk - 1) / kParallelChunk, threads,
                  [&](std::size_t chunk) {
                    std::vector<int> idx(kq);
                    std::vector<double> d2(kq);
                    const std::size_t end = std::min(which.size(), (chunk + 1) * kParallelChunk);
                    for (std::size_t w = chunk * kParallelChunk; w < end; ++w) {
                      const int found = knn(cloud.points[which[w]], idx.data(), d2.data());
                      if (found < 0)
                        unsettled[w] = 1;
                      else
                        nk.record(which[w], found, idx.data(), d2.data());
                    }
                  });
  std::vector<std::size_t> rest;
  for (std::size_t w = 0; w < which.size(); ++w)
    if (unsettled[w]) rest.push_back(which[w]);
  return rest;
}

NearestK nearest_k(const PointCloud& cloud, int k, int threads, NeighbourSearch search) {
  const std::size_t n = cloud.size();
  NearestK nk{k, std::vector<double>(n), std::vector<int>(n * k, -1)};
  const int kq = k + 1;  // the point itself is among its k + 1 nearest
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  constexpr double kAll = std::numeric_limits<double>::infinity();
  if (search == NeighbourSearch::kdtree) {
    const KdTree tree(cloud.points);
    knn_pass(
        cloud, all, threads,
        [&](const Eigen::Vector3d& q, int* idx, double* d2) { return tree.knn(q, kq, idx, d2); },
        nk);
    return nk;
  }
  // Columns sized for the seabed's density, up to six rings; the few points that leaves
  // unsettled (returns far above the seabed) on columns 8 times larger, as many rings
  // as they need.
  const GridIndex fine(cloud.points, GridIndex::cell_for_knn(cloud.points, kq));
  const std::vector<std::size_t> rest = knn_pass(
      cloud, all, threads,
      [&](const Eigen::Vector3d& q, int* idx, double* d2) {
        return fine.knn(q, kq, kAll, 6, idx, d2);
      },
      nk);
  if (!rest.empty()) {
    const GridIndex coarse(cloud.points, 8 * fine.cell());
    [[maybe_unused]] const auto none = knn_pass(
        cloud, rest, threads,
        [&](const Eigen::Vector3d& q, int* idx, double* d2) {
          return coarse.knn(q, kq, kAll, std::numeric_limits<int>::max() / 2, idx, d2);
        },
        nk);
    assert(none.empty());
  }
  return nk;
}

// Density-normalised: a point's mean distance over the mean of its neighbours' mean
// distances (~1 on the seabed at any beam spacing, large for an isolated return).
std::vector<double> density_ratio(const NearestK& nk, int threads) {
  const std::size_t n = nk.mean_dist.size();
  std::vector<double> ratio(n, 1.0);
  parallel_for(n, threads, [&](std::size_t i) {
    double s = 0;
    int m = 0;
    for (int q = 0; q < nk.k; ++q)
      if (const int j = nk.idx[i * nk.k + q]; j >= 0) s += nk.mean_dist[j], ++m;
    if (m && s > 0) ratio[i] = nk.mean_dist[i] / (s / m);
  });
  return ratio;
}

}  // namespace

std::vector<bool> statistical_outlier_mask(const PointCloud& cloud,
                                           const StatisticalOutlierConfig& c, int threads,
                                           NeighbourSearch search) {
  const std::size_t n = cloud.size();
  std::vector<bool> keep(n, true);
  if (n < static_cast<std::size_t>(c.k) + 2) return keep;
  const std::vector<double> ratio = density_ratio(nearest_k(cloud, c.k, threads, search), threads);
  // Outliers: a ratio above max(min_ratio, mean + n_sigma standard deviations).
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
