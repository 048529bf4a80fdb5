#pragma once
// Spike removal on a submap cloud: points whose height departs from the median of
// their grid cell by more than max(min_deviation, k * 1.4826 * MAD) are removed.
// The floor of min_deviation keeps real relief (pipelines, pockmark walls) intact.
#include <cstddef>
#include <vector>

#include "core/point_cloud.hpp"

namespace slam {

/// Settings of the filters' "spike" stage (on when "spike" is in filters.order).
struct SpikeFilterConfig {
  double cell_size = 2.0;      ///< [m]
  double k_mad = 5.0;          ///< [-] robust sigmas
  double min_deviation = 1.0;  ///< [m] never reject closer than this to the median
  int min_cell_points = 5;     ///< cells with fewer points are left alone
};

/// Returns a keep-mask (true = keep) for `cloud` (z is up in its frame).
std::vector<bool> spike_mask(const PointCloud& cloud, const SpikeFilterConfig& config);

/// Removes the rejected points (and their per-point data in `parallel`, if given).
std::size_t apply_mask(const std::vector<bool>& keep, PointCloud& cloud,
                       std::vector<std::uint32_t>* parallel = nullptr);

}  // namespace slam
