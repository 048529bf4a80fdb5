#pragma once
// Statistical outlier removal: for every point the mean distance d to its k nearest
// neighbours, normalised by the mean d of those neighbours (multibeam density varies
// several-fold across the swath; the ratio is ~1 on the seabed at any beam spacing).
// Points whose ratio exceeds max(min_ratio, mu + n_sigma * sigma of all ratios in the
// cloud) are removed. Catches isolated returns away from the seabed.
#include <vector>

#include "core/point_cloud.hpp"
#include "filters/grid_index.hpp"

namespace slam {

struct StatisticalOutlierConfig {
  int k = 8;               ///< [-] neighbours per point
  double n_sigma = 3.0;    ///< [-] threshold above the mean ratio, in sigmas of the ratios
  double min_ratio = 2.0;  ///< [-] never remove a point closer than this to its neighbours' spacing
};

/// Keep-mask (true = keep). Deterministic for any thread count.
std::vector<bool> statistical_outlier_mask(const PointCloud& cloud,
                                           const StatisticalOutlierConfig& config,
                                           int num_threads = 1,
                                           NeighbourSearch search = NeighbourSearch::grid);

void validate(const StatisticalOutlierConfig& config, const char* prefix);

}  // namespace slam
