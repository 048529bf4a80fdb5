#include "spatial/kdtree.hpp"

#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace slam {
namespace {

struct CloudAdaptor {
  const std::vector<Eigen::Vector3d>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                 CloudAdaptor, 3, int>;

// Single nearest neighbour whose search ball starts at the gate, so that far queries
// (outside the overlap) prune almost the whole tree.
class GatedNearest {
 public:
  using DistanceType = double;
  using IndexType = int;
  GatedNearest(double max_sq, int index) : best_(max_sq), index_(index) {}
  std::size_t size() const { return index_ >= 0 ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(double d, int i) {
    if (d < best_) {
      best_ = d;
      index_ = i;
    }
    return true;
  }
  double worstDist() const { return best_; }
  int index() const { return index_; }

 private:
  double best_;
  int index_ = -1;
};

}  // namespace

struct KdTree::Impl {
  CloudAdaptor adaptor;
  Tree tree;
  explicit Impl(const std::vector<Eigen::Vector3d>& p)
      : adaptor{&p}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points)
    : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;

std::size_t KdTree::size() const { return impl_->adaptor.pts->size(); }

int KdTree::nearest(const Eigen::Vector3d& q, double max_sq_dist, double* sq_dist, int hint) const {
  if (size() == 0) return -1;
  double bound = max_sq_dist;
  int start = -1;
  if (hint >= 0) {
    const double d = (q - (*impl_->adaptor.pts)[hint]).squaredNorm();
    if (d < max_sq_dist) bound = std::nextafter(d, max_sq_dist), start = hint;
  }
  GatedNearest result(bound, start);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams(0, 0.0f, false));
  if (result.index() >= 0 && sq_dist)
    *sq_dist = (q - (*impl_->adaptor.pts)[result.index()]).squaredNorm();
  return result.index();
}

int KdTree::knn(const Eigen::Vector3d& q, int k, int* indices, double* sq_dists) const {
  if (size() == 0 || k <= 0) return 0;
  nanoflann::KNNResultSet<double, int, int> result(k);
  result.init(indices, sq_dists);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.size();
}

void KdTree::radius(const Eigen::Vector3d& q, double r, std::vector<int>* indices) const {
  indices->clear();
  if (size() == 0) return;
  std::vector<std::pair<int, double>> matches;
  nanoflann::RadiusResultSet<double, int> result(r * r, matches);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams(0, 0.0f, false));
  indices->reserve(matches.size());
  for (const auto& m : matches) indices->push_back(m.first);
}

}  // namespace slam
