#pragma once
// Moving-least-squares smoothing: each point is projected onto a polynomial surface
// fitted to its (at most max_neighbors nearest) neighbours within `radius`, weighted by exp(-d^2 /
// (radius/2)^2): a weighted plane (PCA of the neighbourhood) gives the local frame (u, v, w), then
// w = poly(u, v) of degree `order` (1: the plane, 2: a quadric that keeps curvature,
// e.g. a pipeline's crest or a pockmark's rim) is fitted and the point moved onto it
// along the plane normal. A projection longer than `max_shift` means the local surface
// does not describe the point (a feature edge or a leftover outlier): it stays put.
#include <cstddef>

#include "core/point_cloud.hpp"
#include "filters/grid_index.hpp"

namespace slam {

struct MlsConfig {
  double radius = 2.0;     ///< [m] neighbourhood (a few pings and beams)
  int order = 2;           ///< [-] 1 = plane, 2 = quadric
  int min_neighbors = 8;   ///< [points] fewer (self included): the point stays put
  int max_neighbors = 24;  ///< [points] the nearest this many within radius are used
  double max_shift = 0.1;  ///< [m] longer projections are not applied (~2x the sounding noise)
};

struct MlsResult {
  std::size_t moved = 0;   ///< points projected
  std::size_t kept = 0;    ///< too few neighbours or projection longer than max_shift
  double mean_shift = 0;   ///< [m] over moved points
  double max_applied = 0;  ///< [m] longest applied shift
};

/// Projects the points of `cloud` in place (the point count never changes; the
/// smoothing removes nothing). Deterministic for any thread count.
MlsResult mls_smooth(PointCloud& cloud, const MlsConfig& config, int num_threads = 1,
                     NeighbourSearch search = NeighbourSearch::grid);

void validate(const MlsConfig& config, const char* prefix);

}  // namespace slam
