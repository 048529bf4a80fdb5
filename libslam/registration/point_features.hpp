#pragma once
// Per-point local surface (covariance, normal), computed on demand, and voxel downsampling.
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/point_cloud.hpp"
#include "spatial/kdtree.hpp"

namespace slam {

/// Centroid of the points in each occupied voxel (edge `voxel_size` [m]), in order of first
/// occupation. Sensor covariances, if present, become those of the mean (sum / n^2).
PointCloud voxel_downsample(const PointCloud& cloud, double voxel_size);

struct LocalSurface {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< plane-regularised, (eps, 1, 1)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();         ///< unit, oriented towards +z
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();            ///< [m] centroid of the neighbourhood
  double normal_variance = 0;  ///< [m^2] smallest eigenvalue of the sample covariance
  /// Rows: in-plane axes divided by their standard deviations, so |support * (q - mean)| is
  /// the in-plane Mahalanobis distance of q from the patch (large: q lies beyond it).
  Eigen::Matrix<double, 2, 3> support = Eigen::Matrix<double, 2, 3>::Zero();
  bool valid = false;  ///< enough neighbours for a plane
};

/// Lazily evaluated local surfaces of one cloud, from either the k nearest neighbours of each
/// point (exact, slower) or, for speed, the 3x3x3 block of voxels around the point's voxel
/// (first and second moments summed per voxel, so a surface costs 27 look-ups and is shared by
/// the points of one voxel). ensure() is not thread-safe; the accessors may be read
/// concurrently once it returned.
class SurfaceModel {
 public:
  /// `points` and `tree` (built over the same points) must outlive the model.
  /// voxel > 0: block mode with that edge [m]; voxel == 0: kNN mode; voxel < 0: block mode
  /// with the edge chosen so that a block holds about num_neighbors points.
  /// `support_floor` [m]: least in-plane standard deviation of a block patch's support.
  SurfaceModel(const std::vector<Eigen::Vector3d>& points, const KdTree& tree, int num_neighbors,
               double plane_epsilon, double voxel = 0, double support_floor = 0);

  /// Computes the surfaces of the given point indices that are not done yet (in parallel).
  void ensure(const std::vector<int>& indices, int threads);
  void ensure_all(int threads);

  bool done(int i) const { return state_[slot(i)] != 0; }
  const LocalSurface& at(int i) const { return surfaces_[slot(i)]; }
  std::size_t computed() const { return computed_; }
  /// Block mode: a point of the voxel containing q (its surface is the block's), or -1.
  int point_in_voxel_of(const Eigen::Vector3d& q) const;
  double voxel() const { return voxel_; }

 private:
  int slot(int i) const { return voxel_ > 0 ? slot_of_[i] : i; }
  LocalSurface compute(int slot) const;

  const std::vector<Eigen::Vector3d>& points_;
  const KdTree& tree_;
  int k_;
  double eps_;
  double voxel_ = 0;
  double support_floor_ = 0;
  // Block mode: voxel of each point and the moments of each voxel (about origin_).
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<int> slot_of_;
  std::vector<std::int64_t> key_of_slot_;
  std::vector<int> first_point_of_slot_;
  std::unordered_map<std::int64_t, int> slot_of_key_;
  std::vector<double> moments_;  // 10 per slot: n, sum (3), upper second moments (6)
  std::vector<LocalSurface> surfaces_;
  std::vector<std::uint8_t> state_;
  std::vector<int> pending_;
  std::size_t computed_ = 0;
};

/// The local surface of the given neighbours (exposed for tests).
LocalSurface fit_local_surface(const std::vector<Eigen::Vector3d>& points, const int* neighbors,
                               int count, double plane_epsilon);

}  // namespace slam
