#pragma once
// Map consistency error in the style of Roman & Singh, as used by the MBES
// registration comparison: on an x, y grid, for every cell covered by two or more
// submaps, take for each submap present the mean distance from its points in the
// cell to the nearest point of any other submap in the 3x3 neighbourhood; the cell's
// error is the largest of these. Reported as RMS (and mean, max) over such cells.
// Mode "surface" measures each point's distance to the other submap's local plane (fitted
// to that submap's nearest points in the neighbourhood) instead of to its nearest point:
// on sparse soundings (metre spacing) the point metric's floor is set by the spacing, the
// surface metric's by the sonar noise and the misalignment. Points whose neighbourhood
// holds no plane of the other submap (fewer than 3 non-collinear points) are not scored;
// cells left without a scored point do not count.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/enum_names.hpp"

namespace slam {

struct ConsistencyConfig {
  enum class Mode { kPoint, kSurface };
  double cell_size = 1.0;    ///< [m]
  Mode mode = Mode::kPoint;  ///< point (Roman & Singh) | surface
};
template <>
struct EnumNames<ConsistencyConfig::Mode> {
  static const std::vector<std::pair<ConsistencyConfig::Mode, const char*>>& list() {
    static const std::vector<std::pair<ConsistencyConfig::Mode, const char*>> l = {
        {ConsistencyConfig::Mode::kPoint, "point"}, {ConsistencyConfig::Mode::kSurface, "surface"}};
    return l;
  }
};

/// Throws ConfigError (key prefix `prefix`, e.g. "evaluation.") on a bad value.
void validate(const ConsistencyConfig& config, const char* prefix);

/// One scored cell: its grid index (x in [ix, ix+1) * cell_size, same for y) and error.
struct ConsistencyCell {
  std::int32_t ix = 0, iy = 0;
  float error = 0;  ///< [m]
};

struct ConsistencyResult {
  double rms = 0, mean = 0, max = 0;      ///< [m]
  int cells = 0;                          ///< cells covered by >= 2 submaps
  double cell_size = 0;                   ///< [m] of the grid below
  std::vector<ConsistencyCell> per_cell;  ///< every scored cell (the consistency map)
};

/// `maps[s]` holds the world points of submap s. Deterministic; parallel inside.
ConsistencyResult consistency_error(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                                    const ConsistencyConfig& config);

/// The world points of submap s, built on demand.
using SubmapPoints = std::function<std::vector<Eigen::Vector3d>(std::size_t s)>;

/// The same for `count` submaps whose world points `points(s)` builds, called once per submap
/// in order and dropped once bucketed: the map's world points (24 B a sounding) are never all
/// in memory, only the buckets (floats, 16 B a sounding, bucketed submap by submap).
/// Gives exactly the numbers of the held version.
ConsistencyResult consistency_error(std::size_t count, const SubmapPoints& points,
                                    const ConsistencyConfig& config);

}  // namespace slam
