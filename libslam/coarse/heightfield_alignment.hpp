#pragma once
// Correspondence-free coarse alignment on 2.5-D height fields: both submaps gridded in
// the target frame, each detrended by its least-squares plane; every yaw step x every
// (x, y) shift within the search window is scored by the normalised cross-correlation
// (NCC) of the overlapping cells, coarse to fine (cell doubling per level). The yaw step
// of a level turns the farthest source cell by one cell. Ambiguity: the best other local
// maximum of the coarsest score map at least exclusion_radius away, over the best.
#include "coarse/coarse_alignment.hpp"

namespace slam {

CoarseResult heightfield_align(const PointCloud& target, const PointCloud& source,
                               const Eigen::Isometry3d& T_target_source_init,
                               const CoarseConfig& config);

}  // namespace slam
