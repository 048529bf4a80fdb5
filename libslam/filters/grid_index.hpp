#pragma once
// Neighbour search for the filters on a submap's cloud: the points bucketed into square
// columns of a dense grid over x, y (z is up in a submap's frame and the seabed a 2.5-D
// surface, so a column holds a few points of a few pings), sorted inside each column by
// an optional per-point key (e.g. the ping rank), then by index. Radius queries up to one
// cell visit the 3 x 3 columns around the query; k-nearest queries grow rings of columns,
// skip columns farther than the k-th candidate, and report when `max_ring` rings could
// not prove the answer complete (a return far above the seabed: the caller then asks a
// coarser grid). Answers do not depend on the order of queries, so parallel loops over them
// are deterministic.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace slam {

/// The neighbour search of the statistical, time and MLS filters: the grid, or a kd-tree
/// over the whole cloud (the earlier implementation, kept as the reference that the
/// benchmark times and the tests compare with; same answers, slower).
enum class NeighbourSearch { grid, kdtree };

class GridIndex {
 public:
  /// Builds over `points` (which must outlive the index) with columns of `cell` [m] (made
  /// larger if the grid would have more than max(4 n, 4096) columns). `sort_key`
  /// (optional, one per point) orders the points inside each column.
  GridIndex(const std::vector<Eigen::Vector3d>& points, double cell,
            const std::vector<int>* sort_key = nullptr);

  /// A column size [m] for k-nearest queries on `points`: half the radius holding k
  /// points at the cloud's areal density (taken over the occupied 2 m cells).
  static double cell_for_knn(const std::vector<Eigen::Vector3d>& points, int k);

  double cell() const { return cell_; }

  /// Column coordinates of a position (may lie outside the grid).
  Eigen::Vector2i column_of(const Eigen::Vector3d& p) const;

  /// The points of one column as [begin, end) of point indices (empty outside the grid).
  struct Span {
    const int* begin = nullptr;
    const int* end = nullptr;
  };
  Span points_in(const Eigen::Vector2i& column) const;

  /// The k nearest points of q within max_dist [m], closest first (ties by index), into
  /// indices / sq_dists (room for k). Returns how many, or -1 if rings up to `max_ring`
  /// columns around q could not prove the answer complete.
  int knn(const Eigen::Vector3d& q, int k, double max_dist, int max_ring, int* indices,
          double* sq_dists) const;

 private:
  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<int> order_;          ///< point indices grouped by column
  std::vector<std::size_t> start_;  ///< column c holds order_[start_[c], start_[c + 1])
};

}  // namespace slam
