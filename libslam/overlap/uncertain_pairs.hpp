#pragma once
// Candidate pairs widened by the pose uncertainty: with large drift, dead-reckoning
// footprints miss true overlaps. A pair (i, j) is a candidate if the footprints overlap
// as they are, or once footprint j is dilated by k sigma_ij, where sigma_ij is the
// relative horizontal uncertainty of the two submaps accumulated along the odometry
// chain between them (sigma_ij^2 = sum of the odometry edges' horizontal variances).
#include <vector>

#include "overlap/footprint.hpp"

namespace slam {

/// `chain_variance[i]`: horizontal variance [m^2] accumulated along the odometry chain
/// from submap 0 to submap i (non-decreasing, one per footprint). Pairs found as they
/// are keep dilation = 0; pairs found only after dilation carry its radius [m]. With
/// config.uncertainty_sigmas <= 0 this is find_overlapping_pairs.
std::vector<SubmapPair> find_candidate_pairs(const std::vector<Footprint>& footprints,
                                             const std::vector<double>& chain_variance,
                                             const OverlapConfig& config);

}  // namespace slam
