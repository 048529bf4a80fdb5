#pragma once
// Correspondence-free coarse alignment on 2.5-D height fields: both submaps gridded in
// the target frame, each detrended by its least-squares plane; every yaw step x every
// (x, y) shift within the search window is scored by the normalised cross-correlation
// (NCC) of the overlapping cells, coarse to fine (cell doubling per level). The yaw step
// of a level turns the farthest source cell by one cell. The `hypotheses` best distinct
// peaks of the coarsest level are each refined to the finest; the best refined one is the
// answer. Ambiguity: the larger of (best other refined peak at least exclusion_radius
// away) / best, and (best coarsest score that far from the winner's coarse peak, peak or
// not: ridges, plateaus; twice that far) / the winner's coarse score. An answer within one coarsest
// cell of the window's edge is a failure (the true peak may lie outside).
#include "coarse/coarse_alignment.hpp"

namespace slam {

CoarseResult heightfield_align(const PointCloud& target, const PointCloud& source,
                               const Eigen::Isometry3d& T_target_source_init,
                               const CoarseConfig& config);

}  // namespace slam
