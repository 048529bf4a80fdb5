#pragma once
// The world points of a map without holding them (bounded memory, issue 18): point i of
// submap s is T_world_submap[s] * p, computed when it is read exactly as world_points
// computes it (same bits), instead of a whole map's points materialised (24 B a sounding).
// Or points already held (the refinement's per-ping map, tests), read in place.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "submap/submap.hpp"

namespace slam {

class PlacedPoints {
 public:
  /// Submap s placed at T_world_submap[s]; both must outlive the view.
  PlacedPoints(const std::vector<Submap>& submaps,
               const std::vector<Eigen::Isometry3d>& T_world_submap)
      : submaps_(&submaps), T_(&T_world_submap) {}
  /// Points held already, per submap; they must outlive the view.
  explicit PlacedPoints(const std::vector<std::vector<Eigen::Vector3d>>& held) : held_(&held) {}

  std::size_t submaps() const { return held_ ? held_->size() : submaps_->size(); }
  std::size_t size(std::size_t s) const {
    return held_ ? (*held_)[s].size() : (*submaps_)[s].cloud.points.size();
  }
  std::size_t total() const {
    std::size_t n = 0;
    for (std::size_t s = 0; s < submaps(); ++s) n += size(s);
    return n;
  }
  /// World point i of submap s.
  Eigen::Vector3d at(std::size_t s, std::size_t i) const {
    if (held_) return (*held_)[s][i];
    return (*T_)[s] * (*submaps_)[s].cloud.points[i];
  }

 private:
  const std::vector<Submap>* submaps_ = nullptr;
  const std::vector<Eigen::Isometry3d>* T_ = nullptr;
  const std::vector<std::vector<Eigen::Vector3d>>* held_ = nullptr;
};

}  // namespace slam
