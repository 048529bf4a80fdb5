#pragma once
// Time filter over consecutive pings: a sounding is kept only if at least
// `min_support` soundings of the previous `pings` pings lie within `radius` of it
// (in the cloud's frame, e.g. a submap's). The seabed is seen again by the next pings;
// a spike or a return from the water column is not. The first pings of a stream have
// fewer predecessors, so their window is completed with the following pings.
#include <cstdint>
#include <vector>

#include "core/point_cloud.hpp"
#include "filters/grid_index.hpp"

namespace slam {

struct TimeFilterConfig {
  int pings = 3;        ///< [pings] window of previous pings
  double radius = 2.0;  ///< [m] support radius (above ping spacing and outer-beam spacing)
  int min_support = 1;  ///< [soundings] needed in the window
};

/// Keep-mask (true = keep). `ping_of_point[i]` is the ping index of point i (any order).
std::vector<bool> time_filter_mask(const PointCloud& cloud,
                                   const std::vector<std::uint32_t>& ping_of_point,
                                   const TimeFilterConfig& config, int num_threads = 1,
                                   NeighbourSearch search = NeighbourSearch::grid);

void validate(const TimeFilterConfig& config, const char* prefix);

}  // namespace slam
