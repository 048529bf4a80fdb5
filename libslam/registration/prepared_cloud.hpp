#pragma once
// A cloud prepared for registration once and aligned many times (the preprocess / align split
// of small_gicp): the downsampled points, their kd-tree, and the local surfaces that the
// registrations asked for, kept between registrations. A submap takes part in 3-10
// registrations in a run (its pairs, the basin test's two restarts, the pose vote, the
// refinement passes); each used to downsample it, build its tree and fit its surfaces again.
//
// The surfaces are pure functions of the downsampled points and the surface parameters, so a
// registration gives the same answer from a fresh or a reused PreparedCloud.
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "core/point_cloud.hpp"
#include "registration/point_features.hpp"
#include "spatial/kdtree.hpp"

namespace slam {

/// What the surfaces of a cloud depend on (registration/point_features.hpp, SurfaceModel).
struct SurfaceParams {
  int num_neighbors = 20;       ///< per surface (kNN mode), or the target of a block (auto edge)
  double plane_epsilon = 1e-3;  ///< covariance eigenvalues (eps, 1, 1) per point
  double voxel = -1;            ///< [m] block edge; 0: exact kNN; < 0: edge from the data
  double support_floor = 0;     ///< [m] least in-plane standard deviation of a block patch
  bool operator<(const SurfaceParams& o) const {
    return std::tie(num_neighbors, plane_epsilon, voxel, support_floor) <
           std::tie(o.num_neighbors, o.plane_epsilon, o.voxel, o.support_floor);
  }
};

class PreparedCloud {
 public:
  /// Downsamples `cloud` with voxel_size [m] (0: kept as is) and builds the tree.
  PreparedCloud(const PointCloud& cloud, double voxel_size);
  PreparedCloud(const PreparedCloud&) = delete;
  PreparedCloud& operator=(const PreparedCloud&) = delete;

  double voxel_size() const { return voxel_size_; }
  /// The downsampled points (with their sensor covariances, if the input had them).
  const PointCloud& cloud() const { return cloud_; }
  std::size_t size() const { return cloud_.size(); }
  const KdTree& tree() const { return *tree_; }
  /// Index of the first non-finite input point, or -1; input size (before downsampling).
  long first_non_finite() const { return first_non_finite_; }
  std::size_t input_size() const { return input_size_; }

  /// The surface model with these parameters, built on first use and kept; surfaces are filled
  /// on demand by the registrations. Not thread-safe: one registration at a time per cloud.
  SurfaceModel& surfaces(const SurfaceParams& params);
  /// Surface models built so far (for tests and statistics).
  std::size_t num_surface_models() const { return models_.size(); }

 private:
  double voxel_size_ = 0;
  std::size_t input_size_ = 0;
  long first_non_finite_ = -1;
  PointCloud cloud_;
  std::unique_ptr<KdTree> tree_;
  std::map<SurfaceParams, std::unique_ptr<SurfaceModel>> models_;
};

}  // namespace slam
