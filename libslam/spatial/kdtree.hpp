#pragma once
// 3-D kd-tree over a point vector (nanoflann behind a pimpl, so no header pulls it in).
#include <Eigen/Core>
#include <memory>
#include <vector>

namespace slam {

class KdTree {
 public:
  /// Builds over `points`, which must outlive the tree and stay unchanged.
  explicit KdTree(const std::vector<Eigen::Vector3d>& points);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  /// Nearest point within sqrt(max_sq_dist) of q: its index, or -1 if none.
  /// `sq_dist` receives the squared distance [m^2] when found.
  /// `hint` (>= 0): a point known to be close (e.g. last iteration's match); exact anyway,
  /// but the search starts with its distance as the bound and prunes much more.
  int nearest(const Eigen::Vector3d& q, double max_sq_dist, double* sq_dist, int hint = -1) const;

  /// Up to k nearest points, closest first; returns how many were found.
  int knn(const Eigen::Vector3d& q, int k, int* indices, double* sq_dists) const;

  /// All points within radius [m] of q (unordered).
  void radius(const Eigen::Vector3d& q, double radius, std::vector<int>* indices) const;

  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam
