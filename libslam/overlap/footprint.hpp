#pragma once
// Swath footprints on a horizontal coverage grid, and the overlapping submap pairs
// they imply. Real footprints (cells actually hit by soundings), so crossing lines
// and irregular swaths are found — not bounding-box corner tests.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace slam {

struct OverlapConfig {
  double cell_size = 4.0;       ///< [m] coverage grid cell
  int min_points_per_cell = 2;  ///< a cell counts as covered with at least this many soundings
  double min_overlap = 0.08;    ///< [-] shared cells / cells of the smaller footprint
  int min_shared_cells = 20;    ///< and at least this many shared cells
  /// Candidate pairs widened by the pose uncertainty (uncertain_pairs.hpp): a pair is
  /// also a candidate if its footprints overlap after one is dilated by this many sigma
  /// of their relative horizontal uncertainty along the odometry chain. 0 = off.
  double uncertainty_sigmas = 0;  ///< [sigma]
  double max_dilation = 60;       ///< [m] cap on the dilation radius
  /// Also look for pairs at the poses of the graph solved so far, as each submap is added
  /// (pipeline step 3): with drift of tens of metres the dead-reckoning footprints miss
  /// overlaps that the corrected poses show.
  bool predicted_poses = false;
};

/// Covered cells of one submap, as sorted cell keys.
struct Footprint {
  double cell_size = 0;
  std::vector<std::int64_t> cells;  ///< sorted, unique
};

struct SubmapPair {
  int target = 0, source = 0;  ///< submap indices, target < source
  double overlap = 0;          ///< [-] shared / smaller footprint
  int shared_cells = 0;
  bool consecutive = false;  ///< source == target + 1 (also linked by odometry)
  double dilation = 0;       ///< [m] found only with the footprint dilated this much (0: as is)
};

std::int64_t cell_key(double x, double y, double cell_size);

Footprint make_footprint(const std::vector<Eigen::Vector3d>& world_points,
                         const OverlapConfig& config);

/// Number of cells two footprints share.
int shared_cells(const Footprint& a, const Footprint& b);

/// Whether footprints a (target) and b (source) overlap by at least the configured amount;
/// if so, `pair` is filled with their indices i < j and the overlap.
bool overlapping_pair(const Footprint& a, const Footprint& b, int i, int j,
                      const OverlapConfig& config, SubmapPair& pair);

/// All pairs whose footprints overlap by at least the configured amount.
std::vector<SubmapPair> find_overlapping_pairs(const std::vector<Footprint>& footprints,
                                               const OverlapConfig& config);

}  // namespace slam
